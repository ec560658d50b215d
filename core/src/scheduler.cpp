#include "ricochet/internal/scheduler.hpp"
#include "ricochet/version.hpp"

#include "ricochet/internal/diagnostics.hpp"
#include "ricochet/errors.hpp"
#include "ricochet/results.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <unistd.h>
#include <cstdlib>

namespace ricochet {

namespace {
/// The least multiple of `step` above `n`.
std::uint64_t nextMultiple(std::uint64_t n, std::uint64_t step) { return (n / step + 1) * step; }
using Clock = std::chrono::steady_clock;

/// Whether the particles' records reach `fromBytes`, or what the environment variable `name` (on, off) says
/// instead, so that both ways can be timed, and tested, at any size.
bool onFromSize(const char* name, std::size_t particles, std::size_t fromBytes) {
    if (const char* force = std::getenv(name)) {
        const std::string value = force;
        if (value == "on") return true;
        if (value == "off") return false;
        throw InputError("environment variable " + std::string(name) + " = '" + value + "': expected on or off");
    }
    return particles * sizeof(Particle) >= fromBytes;
}
}  // namespace

std::size_t Scheduler::lookAheadFromBytes() {
    long l2 = 0;
#ifdef _SC_LEVEL2_CACHE_SIZE
    l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
#endif
    return 2 * (l2 > 0 ? std::size_t(l2) : std::size_t(512) << 10);
}

Scheduler::Scheduler(System& system) : sys_(system) {
    sys_.stop.clear();
    if (!sys_.dynamics || !sys_.boundary || !sys_.interaction || !sys_.neighbourhood)
        throw InputError("a state needs a Dynamics, a Boundary, an Interaction and a Neighbourhood");
    if (const auto problems = runProblems(sys_); !problems.empty()) throw InputError(problems.front());
    for (auto& o : sys_.outputs) {
        if (o->hooks() & Output::Collisions) collisionHooks_.push_back(o.get());
        if (o->hooks() & Output::Samples) sampleHooks_.push_back(o.get());
        if (o->hooks() & Output::Prefetches) prefetchHooks_.push_back(o.get());
        if (o->hooks() & Output::Kicks) kickHooks_.push_back(o.get());
    }
    hasLocals_ = !sys_.locals.empty();
    // Rebasing is O(N); every 64 N events it costs under 2 % of one event each.
    rebaseEvery_ = 64 * std::max<std::uint64_t>(sys_.size(), 1024);
    nextRebase_ = nextMultiple(sys_.events, rebaseEvery_);
    streams_ = !sys_.dynamics->streams()      ? Streaming::None
               : sys_.dynamics->accelerated() ? Streaming::Parabolas
                                              : Streaming::Lines;
    wideQueue_ = sys_.size() * sizeof(Particle) < kWideQueueBelowBytes;
    lookAhead_ = onFromSize("RICOCHET_LOOK_AHEAD", sys_.size(), lookAheadFromBytes());
    spreadPrefetches_ = onFromSize("RICOCHET_SPREAD_PREFETCHES", sys_.size(), kSpreadFromBytes);
    sys_.neighbourhood->build();
    // The scheduler owns the pending events while it lives; exportEvents() hands them back.
    if (sys_.pendingEvents.size() == sys_.size()) restoreEvents();
    else predictAll();
    std::vector<PendingEvent>().swap(sys_.pendingEvents);  // freed, not just emptied (24 MB at N = 10^6)
    updateNextSystemEvent();
}

void Scheduler::tuneQueue(double shift) {
    // Bucket width from the density of the earliest pending events, so a bucket near the front holds about
    // one event: the k-th earliest of N events lies at about k / (event rate). (The mean time to the next
    // event is no good: its long tail of far crossings and stale predictions made buckets near the front
    // hold hundreds of events at N = 10^6.) Tuning changes speed only, never the order of events.
    const std::uint32_t n = std::uint32_t(std::max<std::size_t>(sys_.size(), 1));
    std::vector<double> ahead;
    ahead.reserve(sys_.size());
    queue_.forEachKey([&](double key) {
        if (std::isfinite(key)) ahead.push_back(key - shift - sys_.now);
    });
    double width = 1.0 / n;
    if (!ahead.empty()) {
        const std::size_t k = std::max<std::size_t>(1, ahead.size() / 16);
        std::nth_element(ahead.begin(), ahead.begin() + std::ptrdiff_t(k - 1), ahead.end());
        const double front = ahead[k - 1];
        if (front > 0 && std::isfinite(front)) width = front / double(k);
    }
    // A window of N/4 buckets holds the next ~N/4 events, the rest wait in the overflow. Where the
    // window was 2N buckets, nearly every new event went to a bucket at random in an array of 8 MB at
    // N = 10^6, a cache miss; now most go to the overflow (a mark in the node), and the window is re-spread every ~N/4
    // events by reading the nodes in order. +10 % at 10^6 and +7 % at 32 000 against 2N (N/8: about the same,
    // N/2: 2 % less, N/16: 10 % less at 10^6). A small system's buckets stay in the cache whatever their number:
    // there 2N buckets re-spread 8 times less often (callgrind: 113 instructions per collision less at N = 4 000).
    queue_.shiftAndRespread(shift, sys_.now, width, std::max<std::uint32_t>(wideQueue_ ? 2 * n : n / 4, 1));
}

void Scheduler::predictAll() {
    queue_.reset(std::uint32_t(sys_.size()), sys_.now, 1.0, 1);
    predictEvery();
    tuneQueue();
}

void Scheduler::predictEvery() {
    // In id order the records and lists stream in by themselves; the partners' records, at random, are asked
    // for a few particles ahead (the neighbourhoods' gather does not: the run's look-ahead has done it there).
    const std::uint32_t n = std::uint32_t(sys_.size());
    for (std::uint32_t i = 0; i < n; ++i) {
        if (i + kPredictAhead < n) sys_.neighbourhood->prefetchCandidates(i + kPredictAhead);
        predict(i);
    }
}

void Scheduler::predictEach(const std::vector<std::uint32_t>& ids) {
    for (std::size_t k = 0; k < ids.size(); ++k) {
        if (k + kPredictAhead < ids.size()) sys_.neighbourhood->prefetchCandidates(ids[k + kPredictAhead]);
        predict(ids[k]);
    }
}

namespace {

const char* kForgetEvents =
    "; the saved events do not belong to these particles and neighbourhood rows: 'ricochet edit STATE -o OUT "
    "--forget-events' drops them (the run then predicts afresh, no longer bit-identical)";

std::string eventRow(std::uint32_t i, const PendingEvent& e) {
    return "<Events> row " + std::to_string(i) + " (kind " + std::to_string(int(e.kind)) + ", time " +
           formatDouble(e.time) + ", partner " + std::to_string(e.partner) + ")";
}

/// A saved event is what predict() would give now, from the particle and the neighbourhood as loaded: a
/// neighbourhood event equals the neighbourhood's next event (its data exactly, its time up to rounding); a pair
/// event comes no later than it and names another particle whose count has not passed; none means that the
/// neighbourhood has nothing either. An event that is not is refused: run would crash on foreign data, or let
/// the particle pass its cell or list unseen.
void checkSavedEvent(const System& sys, std::uint32_t i, const PendingEvent& e) {
    // Predicted when the particle was last streamed, at its own time (predict() streams it first): asked at
    // that time, the neighbourhood repeats the prediction (a strip refresh asked later may come out otherwise).
    std::uint32_t data = 0;
    const double asked = sys.dynamics->streams() ? std::min(sys.particles[i].t, sys.now) : sys.now;
    const double crossing = sys.neighbourhood->nextEvent(i, asked, data);
    // The particle's earliest local event, as predict() finds it (the first local wins a tie).
    double local = INFINITY;
    for (const auto& l : sys.locals) {
        std::uint32_t unused = 0;
        local = std::min(local, l->nextEvent(i, asked, unused));
    }
    const double own = std::min(crossing, local);
    auto slackAt = [&sys](double t) {
        return 1e-9 * (1 + std::fabs(sys.now) + (std::isfinite(t) ? std::fabs(t) : 0.0));
    };
    const double slack = slackAt(own);
    const std::string row = eventRow(i, e);
    if (e.kind != PendingEvent::None && !(std::isfinite(e.time) && e.time >= sys.now))
        throw InputError(row + ": the time is not finite and at or after the clock (now = " + formatDouble(sys.now) +
                         ")" + kForgetEvents);
    switch (e.kind) {
        case PendingEvent::None:
            if (std::isfinite(own))
                throw InputError(row + ": no event, but the " + (crossing <= local ? "neighbourhood" : "local") +
                                 " has one at " + formatDouble(own) + kForgetEvents);
            return;
        case PendingEvent::Pair:
            if (e.partner >= sys.size() || e.partner == i)
                throw InputError(row + ": partner " + std::to_string(e.partner) + " is " +
                                 (e.partner == i ? "the particle itself" : "not a particle") + kForgetEvents);
            if (e.partnerCount > sys.particles[e.partner].count)
                throw InputError(row + ": partner_count " + std::to_string(e.partnerCount) + " is ahead of particle " +
                                 std::to_string(e.partner) + "'s count " +
                                 std::to_string(sys.particles[e.partner].count) + kForgetEvents);
            if (e.time > own + slack)
                throw InputError(row + ": the collision comes after the particle's " +
                                 (crossing <= local ? "neighbourhood" : "local") + " event at " + formatDouble(own) +
                                 kForgetEvents);
            return;
        case PendingEvent::Neighbourhood:
            if (data != e.partner || !(std::fabs(e.time - crossing) <= slackAt(crossing)))
                throw InputError(row + ": the neighbourhood predicts event data " + std::to_string(data) + " at " +
                                 formatDouble(crossing) + " from the saved positions and rows" + kForgetEvents);
            if (local < crossing - slack)
                throw InputError(row + ": the neighbourhood event comes after the particle's local event at " +
                                 formatDouble(local) + kForgetEvents);
            return;
        case PendingEvent::Local: {
            if (e.partnerCount >= sys.locals.size())
                throw InputError(row + ": local " + std::to_string(e.partnerCount) + " does not exist (the state has " +
                                 std::to_string(sys.locals.size()) + ")" + kForgetEvents);
            std::uint32_t saved = 0;
            const double t = sys.locals[e.partnerCount]->nextEvent(i, asked, saved);
            if (saved != e.partner || !(std::fabs(e.time - t) <= slackAt(t)))
                throw InputError(row + ": local " + std::to_string(e.partnerCount) + " (" +
                                 sys.locals[e.partnerCount]->type() + ") predicts event data " + std::to_string(saved) +
                                 " at " + formatDouble(t) + " from the saved positions" + kForgetEvents);
            if (t > own + slack)
                throw InputError(row + ": the local event comes after the particle's " +
                                 (crossing <= local ? "neighbourhood" : "local") + " event at " + formatDouble(own) +
                                 kForgetEvents);
            return;
        }
    }
    throw InputError(row + ": unknown event kind" + kForgetEvents);
}

}  // namespace

void Scheduler::restoreEvents() {
    queue_.reset(std::uint32_t(sys_.size()), sys_.now, 1.0, 1);
    for (std::uint32_t i = 0; i < sys_.size(); ++i) {
        const PendingEvent& e = sys_.pendingEvents[i];
        checkSavedEvent(sys_, i, e);
        queue_.update(i, e.time, ScheduledEvent{e.partner, e.partnerCount, e.kind});
    }
    tuneQueue();
}

void Scheduler::exportEvents() {
    sys_.pendingEvents.resize(sys_.size());
    for (std::uint32_t i = 0; i < sys_.size(); ++i) {
        const ScheduledEvent& e = queue_.payload(i);
        sys_.pendingEvents[i] = PendingEvent{queue_.time(i), e.kind, e.partner, e.partnerCount};
    }
}

void Scheduler::predict(std::uint32_t i) {
    if (soonCount_) drainCandidatePrefetches();
    // Nearly every particle predicted has just been streamed to now by its event (a collision, a rebuild): then
    // streaming it again would add v * 0 to each coordinate, which changes no bit (but that of a -0).
    if (streams_ == Streaming::Lines) {
        if (Particle& p = sys_.particles[i]; p.t != sys_.now) p.streamTo(sys_.now);
    } else if (streams_ == Streaming::Parabolas) sys_.dynamics->stream(sys_.particles[i], sys_.now);
    // Candidates first: a neighbourhood may prefetch the partners' records, which then arrive while the
    // particle's own next event is computed.
    candidates_.clear();
    sys_.neighbourhood->gather(i, sys_.now, candidates_);
    std::uint32_t data = 0;
    const double crossing = sys_.neighbourhood->nextEvent(i, sys_.now, data);
    if (hasLocals_) [[unlikely]]
        return predictWithLocals(i, crossing, data);
    candidates_.horizon = crossing;  // a pair event must be no later than the crossing to be scheduled
    const PairEvent pair = sys_.interaction->predict(i, candidates_, sys_.now);
    if (pair.time <= crossing && std::isfinite(pair.time))
        queue_.update(i, pair.time, {pair.partner, sys_.particles[pair.partner].count, PendingEvent::Pair});
    else if (std::isfinite(crossing)) queue_.update(i, crossing, {data, 0, PendingEvent::Neighbourhood});
    else queue_.update(i, INFINITY, ScheduledEvent{});
}

void Scheduler::predictWithLocals(std::uint32_t i, double crossing, std::uint32_t data) {
    // predict()'s end with the particle's local events among its own: a function of its own, so that a scene
    // without locals runs predict() as it was (callgrind: predict() 2 % above its cost before locals, 13 % with one
    // path for both).
    ScheduledEvent own{data, 0, PendingEvent::Neighbourhood};
    double ownTime = crossing;
    if (const LocalEvent local = earliestLocal(i); local.time < ownTime)
        ownTime = local.time, own = {local.data, local.which, PendingEvent::Local};
    candidates_.horizon = ownTime;
    const PairEvent pair = sys_.interaction->predict(i, candidates_, sys_.now);
    if (pair.time <= ownTime && std::isfinite(pair.time))
        queue_.update(i, pair.time, {pair.partner, sys_.particles[pair.partner].count, PendingEvent::Pair});
    else if (std::isfinite(ownTime)) queue_.update(i, ownTime, own);
    else queue_.update(i, INFINITY, ScheduledEvent{});
}

Scheduler::LocalEvent Scheduler::earliestLocal(std::uint32_t i) const {
    LocalEvent best;
    for (std::uint32_t k = 0; k < sys_.locals.size(); ++k) {
        std::uint32_t data = 0;
        const double t = sys_.locals[k]->nextEvent(i, sys_.now, data);
        if (t < best.time) best = {t, data, k};
    }
    return best;
}

void Scheduler::prefetchAhead(std::uint32_t i) {
    // Most of an event's time is waiting for memory: for its particles' candidates' records above all, which
    // can be asked for only once the lists are in the cache, which can be asked for only once the queue's node
    // (which names the partner) is. So the events in the queue's next few buckets are fetched in steps, each a
    // bucket or two nearer than the one before: their queue nodes; their particles' records and lists; the
    // partners' records and lists and the candidates' records. +13 % at N = 32 000 and +8 % at 10^6 with
    // NeighbourList, +42 % with CellList stencils at 32 000 (doc/performance.md, "Look-ahead prefetching").
    queue_.prefetchNodesAhead(nodesAhead_, kNodeBuckets);
    queue_.visitAhead(farAhead_, kFarBuckets, 8, [&](std::uint32_t k, const ScheduledEvent&) {
        __builtin_prefetch(&sys_.particles[k]);
        sys_.neighbourhood->prefetch(k);
    });
    queue_.visitAhead(nearAhead_, kNearBuckets, 8, [&](std::uint32_t k, const ScheduledEvent& e) {
        if (spreadPrefetches_) prefetchCandidatesSoon(k);
        else sys_.neighbourhood->prefetchCandidates(k);
        if (e.kind != PendingEvent::Pair) return;
        __builtin_prefetch(&sys_.particles[e.partner]);
        sys_.neighbourhood->prefetch(e.partner);
        queue_.prefetchNode(e.partner);
        for (const Output* o : prefetchHooks_) o->prefetch(k), o->prefetch(e.partner);
    });
    // The partner's candidates, unless the partner has moved on (a stale event: it will not predict now). Its
    // record and node were asked for two buckets ago. When its own event is this one seen from its side (62 %
    // of collisions at N = 32 000), the look-ahead took it for one of the events ahead and asked for them then.
    const ScheduledEvent& e = queue_.payload(i);
    if (e.kind == PendingEvent::Pair && sys_.particles[e.partner].count == e.partnerCount) {
        if (!isMirrorOf(e.partner, i)) sys_.neighbourhood->prefetchCandidates(e.partner);
        queue_.prefetchUnlink(e.partner);
    }
    if (soonCount_) drainCandidatePrefetches();
}

void Scheduler::prefetchCandidatesSoon(std::uint32_t k) {
    if (soonCount_ == kSoonSlots) {  // full: the oldest all at once
        const SoonCandidates& s = soon_[soonFirst_];
        sys_.neighbourhood->prefetchSomeCandidates(s.id, s.from, UINT32_MAX);
        soonFirst_ = (soonFirst_ + 1) % kSoonSlots, --soonCount_;
    }
    soon_[(soonFirst_ + soonCount_++) % kSoonSlots] = {k, 0};
}

void Scheduler::drainCandidatePrefetches() {
    std::uint32_t budget = kSpreadStep;
    while (budget && soonCount_) {
        SoonCandidates& s = soon_[soonFirst_];
        const std::uint32_t n = sys_.neighbourhood->prefetchSomeCandidates(s.id, s.from, budget);
        const std::uint32_t asked = std::min(budget, n > s.from ? n - s.from : 0u);
        s.from += asked;
        budget -= asked;
        if (s.from >= n) soonFirst_ = (soonFirst_ + 1) % kSoonSlots, --soonCount_;
    }
}

bool Scheduler::executeParticleEvent(std::uint32_t i) {
    const ScheduledEvent e = queue_.payload(i);  // a copy: predict(i) overwrites it
    if (e.kind == PendingEvent::Pair) {
        const std::uint32_t j = e.partner;
        if (sys_.particles[j].count != e.partnerCount) {  // the partner moved on since: stale
            predict(i);
            return false;
        }
        CollisionRecord record;
        if (!sys_.interaction->collide(i, j, sys_.now, record)) {
            predict(i);
            return false;
        }
        ++sys_.particles[i].count;
        ++sys_.particles[j].count;
        ++sys_.collisions;
        ++runCollisions_;
        for (Output* o : collisionHooks_) o->onCollision(record);
        predict(i);
        predict(j);
        return true;
    }
    if (e.kind == PendingEvent::Neighbourhood) {
        if (sys_.neighbourhood->execute(i, e.partner, sys_.now)) ++sys_.particles[i].count;
        predict(i);
        return false;
    }
    if (e.kind == PendingEvent::Local) {
        executeLocalEvent(i, e);
        return false;
    }
    throw RunError("internal error: popped particle " + std::to_string(i) + " without an event");
}

void Scheduler::executeLocalEvent(std::uint32_t i, const ScheduledEvent& e) {
    KickRecord record;
    if (sys_.locals[e.partnerCount]->execute(i, e.partner, sys_.now, record)) {
        ++sys_.particles[i].count;  // pair events predicted with the old velocity are stale now
        for (Output* o : kickHooks_) o->onKick(record);
    }
    predict(i);
}

void Scheduler::updateNextSystemEvent() {
    nextSystem_ = SIZE_MAX;
    nextSystemTime_ = INFINITY;
    for (std::size_t k = 0; k < sys_.systemEvents.size(); ++k) {
        double t = sys_.systemEvents[k]->nextTime();
        if (t < nextSystemTime_) nextSystemTime_ = t, nextSystem_ = k;
    }
}

namespace {
/// Collects what a system event changed, so the scheduler re-predicts each particle once afterwards.
class SystemEventContext : public EventContext {
public:
    SystemEventContext(std::vector<std::uint32_t>& changed, std::function<void(const CollisionRecord&)> onCollision,
                       const std::vector<std::unique_ptr<Output>>& outputs)
        : changed_(changed), onCollision_(std::move(onCollision)), outputs_(outputs) {}
    void changed(std::uint32_t i) override { changed_.push_back(i); }
    void collision(const CollisionRecord& record) override { onCollision_(record); }
    void kick(const KickRecord& record) override {
        changed(record.i);
        if (!kickHooksFound_) {  // only events that kick pay for the search, once per firing
            kickHooksFound_ = true;
            for (const auto& o : outputs_)
                if (o->hooks() & Output::Kicks) kickHooks_.push_back(o.get());
        }
        for (Output* o : kickHooks_) o->onKick(record);
    }

private:
    std::vector<std::uint32_t>& changed_;
    std::function<void(const CollisionRecord&)> onCollision_;
    const std::vector<std::unique_ptr<Output>>& outputs_;
    std::vector<Output*> kickHooks_;
    bool kickHooksFound_ = false;
};
}  // namespace

void Scheduler::executeSystemEvent(std::size_t k) {
    sys_.now = nextSystemTime_;
    ++sys_.events;
    ++runEvents_;
    changed_.clear();
    SystemEventContext context(
        changed_,
        [this](const CollisionRecord& record) {
            ++sys_.collisions;
            ++runCollisions_;
            for (Output* o : collisionHooks_) o->onCollision(record);
        },
        sys_.outputs);
    sys_.systemEvents[k]->fire(sys_.now, context);
    std::sort(changed_.begin(), changed_.end());
    changed_.erase(std::unique(changed_.begin(), changed_.end()), changed_.end());
    for (std::uint32_t i : changed_) ++sys_.particles[i].count;
    predictEach(changed_);
    updateNextSystemEvent();
}

void Scheduler::rebase() {
    const double shift = sys_.now;
    if (shift == 0) return;
    for (auto& p : sys_.particles) p.t -= shift;
    for (double& t : nextSample_) t -= shift;
    sys_.timeOrigin += shift;
    sys_.now = 0;
    sys_.boundary->onRebase(shift);
    sys_.dynamics->onRebase(shift);
    sys_.interaction->onRebase(shift);
    sys_.neighbourhood->onRebase(shift);
    for (auto& l : sys_.locals) l->onRebase(shift);
    for (auto& e : sys_.systemEvents) e->onRebase(shift);
    for (auto& o : sys_.outputs) o->onRebase(shift);
    tuneQueue(shift);  // the queued times too
    updateNextSystemEvent();
}

void Scheduler::checkStall() {
    nextStallCheck_ = sys_.events + kStallEvents;
    const double time = sys_.simTime();
    if (time != stallTime_ || sys_.collisions != stallCollisions_) {
        stallTime_ = time;
        stallCollisions_ = sys_.collisions;
        return;
    }
    // Stopped the way a plugin's diagnosis (inelastic collapse) stops a run: the state is saved for inspection.
    const std::uint32_t i = queue_.top();
    const PendingEvent::Kind kind = queue_.payload(i).kind;
    const std::string next =
        nextSystem_ != SIZE_MAX && nextSystemTime_ <= queue_.time(i)
            ? "a system event (" + sys_.systemEvents[nextSystem_]->type() + ")"
        : kind == PendingEvent::Neighbourhood
            ? "a neighbourhood event (" + sys_.neighbourhood->type() + ") of particle " + std::to_string(i)
        : kind == PendingEvent::Local ? "a local event (" + sys_.locals[queue_.payload(i).partnerCount]->type() +
                                            ") of particle " + std::to_string(i)
                                      : "a pair event of particle " + std::to_string(i);
    sys_.stop.request("the run cannot advance: " + std::to_string(kStallEvents) +
                      " events without a collision while the clock stood at t = " + formatDouble(time) +
                      " (next: " + next + "); its times or positions are beyond what the clock resolves");
}

void Scheduler::checkSampling(std::size_t sampler) {
    const std::uint64_t collisions = sys_.collisions - windowCollisions_;
    windowSamples_ = 0;
    windowCollisions_ = sys_.collisions;
    if (collisions * kSamplesPerCollision >= kSampleWindow) return;
    const Output& output = *sampleHooks_[sampler];
    sys_.stop.request("the run cannot advance: " + std::to_string(kSampleWindow) +
                      " samples of the outputs came with " + std::to_string(collisions) + " collisions (the last by " +
                      output.type() + ", every " + formatDouble(output.sampleInterval()) +
                      " in time, at t = " + formatDouble(sys_.simTime()) +
                      "); collisions have grown too rare for a fixed interval of time (a cooling gas?): sample "
                      "by collisions, or drive the system");
}

void Scheduler::run(const StopCondition& stop, const std::function<void(const Progress&)>& progress) {
    const auto wallStart = Clock::now();
    auto lastReport = wallStart;
    RunInfo info;
    info.targetCollisions = stop.collisions == UINT64_MAX ? 0 : stop.collisions;
    info.targetTime = stop.time;
    info.startUp = stop.startUp;
    const std::uint64_t target = stop.collisions == UINT64_MAX ? UINT64_MAX : runCollisions_ + stop.collisions;
    nextStallCheck_ = sys_.events + kStallEvents;
    stallTime_ = sys_.simTime();
    stallCollisions_ = sys_.collisions;
    windowSamples_ = 0;
    windowCollisions_ = sys_.collisions;
    if (!started_) {  // later calls continue the same run: statistics go on
        started_ = true;
        runStartSimTime_ = sys_.simTime();
        for (auto& o : sys_.outputs) o->onRunStart(sys_.now, info);
        for (auto& l : sys_.locals) l->onRunStart(sys_.now);
        nextSample_.clear();
        for (Output* o : sampleHooks_) nextSample_.push_back(sys_.now + o->sampleInterval());
    }

    auto report = [&](Clock::time_point now) {
        Progress pr;
        pr.collisions = runCollisions_;
        pr.target = info.targetCollisions;
        pr.simTime = sys_.simTime();
        pr.targetTime = stop.time;
        pr.wallSeconds = wallSeconds_ + std::chrono::duration<double>(now - wallStart).count();
        progress(pr);
    };

    // A particle event earlier than every system event and sample, and not past the stop, runs without the
    // loop's other tests: `before` is the earliest of those, and changes only where one of them runs.
    double before = INFINITY, stopLocal = INFINITY;
    const auto refresh = [&] {
        before = nextSystemTime_;
        for (double t : nextSample_) before = std::min(before, t);
        stopLocal = stop.time - sys_.timeOrigin;
    };
    refresh();
    while (!sys_.stop.requested()) {
        if (runCollisions_ >= target) break;
        const std::uint32_t i = queue_.top();
        const double particleTime = queue_.time(i);
        if (lookAhead_) prefetchAhead(i);
        if (particleTime < before && particleTime <= stopLocal) [[likely]] {
            sys_.now = particleTime;
            ++sys_.events;
            ++runEvents_;
            executeParticleEvent(i);
        } else if (!otherEvent(i, particleTime, stop)) {
            break;
        } else {
            refresh();
        }
        // At every multiple of rebaseEvery_ total events, so a continued run rebases where an uninterrupted one
        // does (a counter, not a 64-bit division per event).
        if (sys_.events >= nextRebase_) {
            rebase();
            nextRebase_ = nextMultiple(sys_.events, rebaseEvery_);
            refresh();
        }
        if (sys_.events >= nextStallCheck_) checkStall();

        if (progress && (runEvents_ & 0x3fff) == 0) {
            auto now = Clock::now();
            if (now - lastReport >= std::chrono::seconds(1)) {
                lastReport = now;
                report(now);
            }
        }
    }
    // The last line's rate uses the same wall time as the run's total, not the total plus this call.
    const auto wallEnd = Clock::now();
    if (progress) report(wallEnd);
    wallSeconds_ += std::chrono::duration<double>(wallEnd - wallStart).count();
}

bool Scheduler::otherEvent(std::uint32_t i, double particleTime, const StopCondition& stop) {
    double sampleTime = INFINITY;
    std::size_t sampler = 0;
    for (std::size_t k = 0; k < nextSample_.size(); ++k)
        if (nextSample_[k] < sampleTime) sampleTime = nextSample_[k], sampler = k;
    const double next = std::min({particleTime, nextSystemTime_, sampleTime});
    const double stopLocal = stop.time - sys_.timeOrigin;
    if (next > stopLocal) {
        if (std::isfinite(stopLocal)) sys_.now = std::max(sys_.now, stopLocal);
        return false;
    }
    if (!std::isfinite(next)) throw RunError("no events left: nothing will ever happen again (isolated particles?)");

    if (sampleTime <= next) {
        sampleHooks_[sampler]->onSample(sampleTime);
        nextSample_[sampler] += sampleHooks_[sampler]->sampleInterval();
        if (++windowSamples_ == kSampleWindow) checkSampling(sampler);
        return true;
    }
    if (nextSystemTime_ <= particleTime) {
        executeSystemEvent(nextSystem_);
    } else {
        sys_.now = particleTime;
        ++sys_.events;
        ++runEvents_;
        executeParticleEvent(i);
    }
    return true;
}

void Scheduler::report(Results& results) const {
    results.text("run", "version", version());
    results.text("run", "commit", buildCommit());
    results.scalar("run", "collisions", double(runCollisions_));
    results.scalar("run", "events", double(runEvents_));
    results.scalar("run", "total_collisions", double(sys_.collisions));
    results.scalar("run", "sim_time", sys_.simTime());
    results.scalar("run", "run_time", sys_.simTime() - runStartSimTime_);
    results.scalar("run", "wall_time", wallSeconds_);
    results.scalar("run", "collisions_per_second", wallSeconds_ > 0 ? double(runCollisions_) / wallSeconds_ : 0.0);
    results.scalar("run", "particles", double(sys_.size()));
    for (const Plugin* p : std::initializer_list<const Plugin*>{sys_.boundary.get(), sys_.dynamics.get(),
                                                                sys_.interaction.get(), sys_.neighbourhood.get()})
        if (p) p->report(results);
    for (const auto& l : sys_.locals) l->report(results);
    for (const auto& e : sys_.systemEvents) e->report(results);
    // An output that cannot write its files fails the run, but the others still report.
    std::string failed;
    for (const auto& o : sys_.outputs) {
        try {
            o->onRunEnd(sys_.now, results);
        } catch (const WriteError& e) {
            failed += (failed.empty() ? "" : "; ") + std::string(e.what());
        }
    }
    if (!failed.empty()) throw WriteError(failed);
}

}  // namespace ricochet
