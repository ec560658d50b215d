#pragma once
// The event loop: pops the earliest event, checks it is still valid (lazy invalidation), executes it
// through the plugin that owns it, tells the outputs, and re-predicts the particles it changed.
#include "ricochet/internal/event_queue.hpp"
#include "ricochet/system.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ricochet {

class Results;

struct StopCondition {
    std::uint64_t collisions = UINT64_MAX;  ///< stop after this many more collisions
    double time = INFINITY;                 ///< stop at this absolute simulated time
    /// Passed to the outputs when the run starts (RunInfo::startUp).
    StartUp startUp = StartUp::Counts;
};

/// What the scheduler queues with each particle's next event time: a PendingEvent without its time, kept in
/// the queue's node (one cache line for both).
struct ScheduledEvent {
    std::uint32_t partner = 0;       ///< as PendingEvent::partner
    std::uint32_t partnerCount = 0;  ///< as PendingEvent::partnerCount
    PendingEvent::Kind kind = PendingEvent::None;
};

struct Progress {
    std::uint64_t collisions = 0, target = 0;
    double simTime = 0, targetTime = INFINITY, wallSeconds = 0;
};

class Scheduler {
public:
    /// From this size of the particles' records on, the scheduler prefetches the next few events' data
    /// (prefetchAhead; RICOCHET_LOOK_AHEAD=on|off overrides): twice the second-level cache (512 KiB where the
    /// system does not say). Below it the records, lists and queue nodes are mostly in the caches nearest the
    /// core, whose latency the processor hides by itself, and the look-ahead's ~600 instructions per collision
    /// buy nothing: without it, on a 1 MiB L2, the sheared reference box ran 1.13x and N = 32 000 1.03x; at
    /// 2.6 MiB of records (N = 42 592) the look-ahead paid 1.04x, at 4 MiB 1.08x (doc/performance.md).
    static std::size_t lookAheadFromBytes();
    /// Below this size of the particles' records (N < 16 384) the queue's window has 2N buckets, not N/4: the
    /// bucket heads (8 bytes per particle) stay in the cache, and the window is re-spread 8 times less often.
    static constexpr std::size_t kWideQueueBelowBytes = std::size_t(1) << 20;
    /// From this size of the particles' records on, the look-ahead spreads its requests for candidates'
    /// records over each event (see soon_ below; RICOCHET_SPREAD_PREFETCHES=on|off overrides).
    static constexpr std::size_t kSpreadFromBytes = std::size_t(8) << 20;

    explicit Scheduler(System& system);
    /// Whether the scheduler prefetches ahead of the events (lookAheadFromBytes).
    bool looksAhead() const { return lookAhead_; }
    /// Whether the look-ahead, where there is one, spreads its requests for candidates' records over each event
    /// (kSpreadFromBytes).
    bool spreadsPrefetches() const { return spreadPrefetches_; }

    /// Runs until the stop condition (stop.collisions more collisions, or the absolute time stop.time).
    /// Calling it again continues the same run: statistics go on, so a run in chunks equals a run in one go.
    /// `progress` is called about once per second of wall time.
    void run(const StopCondition& stop, const std::function<void(const Progress&)>& progress = {});
    /// Run-level results (counts, timings) and every output's.
    void report(Results& results) const;
    /// Writes pending events back to the System so that a saved state continues exactly.
    void exportEvents();

    double wallSeconds() const { return wallSeconds_; }
    std::uint64_t runCollisions() const { return runCollisions_; }
    std::uint64_t runEvents() const { return runEvents_; }

    /// Re-predicts particle i at the current time (exposed for tests and system events).
    void predict(std::uint32_t i);

private:
    void predictAll();
    /// predict() for every particle, or for each of `ids`, the partners' records asked for a few ahead.
    void predictEvery();
    void predictEach(const std::vector<std::uint32_t>& ids);
    void restoreEvents();
    /// Re-spreads the queue over a window tuned to the pending events, after subtracting `shift` from their times.
    void tuneQueue(double shift = 0);
    void rebase();
    bool executeParticleEvent(std::uint32_t i);
    /// The loop's step when the earliest particle event, i's at particleTime, may not be next: a sample, a system
    /// event or i's event, whichever comes first; false if the run stops first (at stop.time).
    bool otherEvent(std::uint32_t i, double particleTime, const StopCondition& stop);
    /// Particle i's earliest local event (the first local wins a tie).
    struct LocalEvent {
        double time = INFINITY;
        std::uint32_t data = 0, which = 0;
    };
    LocalEvent earliestLocal(std::uint32_t i) const;
    /// predict(i) from its neighbourhood event on, where there are locals.
    void predictWithLocals(std::uint32_t i, double crossing, std::uint32_t data);
    void executeLocalEvent(std::uint32_t i, const ScheduledEvent& e);
    void prefetchAhead(std::uint32_t i);
    /// Whether j's pending event is the pair event with i (i's own seen from j's side).
    bool isMirrorOf(std::uint32_t j, std::uint32_t i) const {
        const ScheduledEvent& e = queue_.payload(j);
        return e.kind == PendingEvent::Pair && e.partner == i;
    }
    /// Queues k's candidates' records for drainCandidatePrefetches (spread prefetches only).
    void prefetchCandidatesSoon(std::uint32_t k);
    void drainCandidatePrefetches();
    void executeSystemEvent(std::size_t k);
    void updateNextSystemEvent();
    /// The stall guard, every kStallEvents events: if neither the clock nor the collision count has moved
    /// since the previous look, the run cannot advance and is stopped with a diagnosis (System::stop).
    void checkStall();
    /// The sampling guard, every kSampleWindow samples: an output that samples at a fixed interval of time
    /// while collisions grow ever rarer (an undriven inelastic gas cooling) would sample without end; more
    /// than kSamplesPerCollision samples per collision over a window stops the run with a diagnosis.
    void checkSampling(std::size_t sampler);

    System& sys_;
    EventQueue<ScheduledEvent> queue_;  ///< every particle's next event, by time
    /// The three steps of prefetching the events a few events ahead (prefetchAhead), and how many of the
    /// queue's buckets ahead each looks (a bucket near the front holds about one entry). Measured at
    /// N = 32 000: 4,3,1 and 8,6,3 are 10 % and 5 % slower than these; 12,8,4 the same.
    EventQueue<ScheduledEvent>::LookAhead nodesAhead_, farAhead_, nearAhead_;
    static constexpr std::uint32_t kNodeBuckets = 6, kFarBuckets = 4, kNearBuckets = 2;
    static constexpr std::uint32_t kPredictAhead = 8;  ///< particles ahead, in predictEvery and predictEach
    /// Where the particles' records outgrow the last cache (from kSpreadFromBytes of them), the look-ahead's
    /// requests for candidates' records are queued here and asked for kSpreadStep at a time, at the end of the
    /// look-ahead and at the start of each prediction, instead of ~30 at once. A burst beyond the ~12 misses a
    /// core keeps in flight stalls it until they return. +4-7 % at N = 10^6; at 32 000, whose records come
    /// from L3, spreading them costs 11 %, so it is off there (doc/performance.md, "Spread prefetches").
    struct SoonCandidates {
        std::uint32_t id, from;
    };
    static constexpr std::uint32_t kSoonSlots = 8, kSpreadStep = 8;
    SoonCandidates soon_[kSoonSlots];
    std::uint32_t soonFirst_ = 0, soonCount_ = 0;
    bool lookAhead_ = true, spreadPrefetches_ = false;
    bool wideQueue_ = false;  ///< below kWideQueueBelowBytes (tuneQueue)
    Candidates candidates_;
    std::vector<Output*> collisionHooks_;
    std::vector<Output*> sampleHooks_;
    std::vector<const Output*> prefetchHooks_;
    std::vector<Output*> kickHooks_;  ///< told of the velocities local events set
    std::vector<double> nextSample_;
    std::vector<std::uint32_t> changed_;
    std::size_t nextSystem_ = SIZE_MAX;
    double nextSystemTime_ = INFINITY;
    std::uint64_t rebaseEvery_ = 0, nextRebase_ = 0;
    /// At 2-30 M events per second, under a second of a frozen clock; no run meets as many events
    /// at one instant without a collision (simultaneous events are a handful).
    static constexpr std::uint64_t kStallEvents = std::uint64_t(1) << 20;
    std::uint64_t nextStallCheck_ = 0, stallCollisions_ = 0;
    double stallTime_ = 0;
    static constexpr std::uint64_t kSampleWindow = std::uint64_t(1) << 16, kSamplesPerCollision = 256;
    std::uint64_t windowSamples_ = 0, windowCollisions_ = 0;
    /// How predict() brings a particle to the clock: chosen once, so that scenes without gravity stream as ever.
    enum class Streaming : std::uint8_t { Lines, Parabolas, None };
    Streaming streams_ = Streaming::Lines;
    bool hasLocals_ = false;
    bool started_ = false;
    std::uint64_t runCollisions_ = 0, runEvents_ = 0;
    double wallSeconds_ = 0;
    double runStartSimTime_ = 0;
};

}  // namespace ricochet
