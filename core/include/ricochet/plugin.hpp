#pragma once
// The plugin kinds the scheduler knows. Concrete plugins live in plugins/ and register themselves;
// nothing in core/ names one of them.
#include "ricochet/params.hpp"
#include "ricochet/particle.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>
#ifdef __SSE2__
#include <emmintrin.h>  // Boundary::nearestInt
#endif

namespace ricochet {

class System;
class Results;

/// Common to every plugin: it describes itself and saves itself, so a final state is a valid start.
class Plugin {
public:
    virtual ~Plugin() = default;
    virtual const PluginSchema& schema() const = 0;
    /// Writes every parameter (defaults included) and any state needed to continue exactly.
    virtual void save(ConfigWriter& out) const = 0;
    /// Local times were shifted by -shift (precision rebasing): move stored times with them.
    virtual void onRebase(double /*shift*/) {}
    /// What the plugin has to say about the run at its end (outputs report in Output::onRunEnd instead); e.g.
    /// an interaction that switched a model on mid-run says when.
    virtual void report(Results& /*results*/) const {}
    const std::string& type() const { return schema().type(); }
    /// The parameters as save() writes them, (name, value) in order: what describes the plugin to a person.
    std::vector<std::pair<std::string, std::string>> parameters() const {
        ptree element;
        ConfigWriter writer(element);
        save(writer);
        std::vector<std::pair<std::string, std::string>> out;
        if (auto attributes = element.get_child_optional("<xmlattr>"))
            for (const auto& [name, value] : *attributes) out.emplace_back(name, value.data());
        return out;
    }
};

// ---------------------------------------------------------------------------------------------------------
/// Free flight between events and the frame in which statistics are taken. Every dynamics here moves
/// particles on straight lab-frame lines (true of Newtonian and of force-free SLLOD); what differs is the
/// peculiar velocity and how the peculiar kinetic tensor evolves between events.
class Dynamics : public Plugin {
public:
    /// Strain rate of the imposed homogeneous shear (flow x, gradient y); 0 for none.
    virtual double shearRate() const { return 0; }
    /// Peculiar velocity (relative to the streaming flow) of lab velocity v at position r.
    virtual Vec3 peculiar(const Vec3& v, const Vec3& /*r*/) const { return v; }
    /// Peculiar velocity of particle p at local time t (p itself is not moved).
    virtual Vec3 peculiarVelocity(const Particle& p, double t) const { return peculiar(p.v, p.positionAt(t)); }
    /// False for velocity-only scenes (DSMC): particles have no trajectories and are never streamed.
    virtual bool streams() const { return true; }
    /// Distance travelled relative to the flow in a free flight of length tau that ends with peculiar
    /// velocity V.
    virtual double flightLength(const Vec3& V, double tau) const { return V.norm() * tau; }
    /// Advances the total peculiar kinetic tensor K = sum m V V over a free flight of length tau in which no
    /// particle collides, and adds its exact time integral to `integral`. O(1): needs only K itself.
    virtual void advanceKinetic(Mat3& K, double tau, Mat3& integral) const { integral += K * tau; }

    /// Constant acceleration of every particle in free flight (gravity, lab frame); zero for none. A
    /// dynamics that has one sets it at construction and never changes it, so that whoever streams
    /// particles can choose the straight-line path once.
    const Vec3& acceleration() const { return acceleration_; }
    bool accelerated() const { return accelerated_; }
    /// Streams p to local time t along its free flight (a parabola under an acceleration, else a line:
    /// Particle::streamTo, bit for bit).
    void stream(Particle& p, double t) const {
        if (!accelerated_) return p.streamTo(t);
        const double dt = t - p.t;
        p.r += (p.v + (0.5 * dt) * acceleration_) * dt;
        p.v += acceleration_ * dt;
        p.t = t;
    }
    /// Position and lab velocity of p at local time t (p itself is not moved); as stream() rounds them.
    Vec3 positionAt(const Particle& p, double t) const {
        if (!accelerated_) return p.positionAt(t);
        const double dt = t - p.t;
        return p.r + (p.v + (0.5 * dt) * acceleration_) * dt;
    }
    Vec3 velocityAt(const Particle& p, double t) const {
        return accelerated_ ? Vec3(p.v + acceleration_ * (t - p.t)) : p.v;
    }

protected:
    void setAcceleration(const Vec3& g) {
        acceleration_ = g;
        accelerated_ = g != Vec3::Zero();
    }

private:
    Vec3 acceleration_ = Vec3::Zero();
    bool accelerated_ = false;
};

// ---------------------------------------------------------------------------------------------------------
/// A periodic box whose images above and below in y may slide along x (Lees-Edwards). A plain periodic box
/// is the case of zero sliding velocity. Images are resolved here, inline, without virtual calls.
class Boundary : public Plugin {
public:
    const Vec3& length() const { return length_; }
    double volume() const { return length_.prod(); }
    /// Velocity of the y+1 image relative to the box (gamma_dot * L_y).
    double slidingVelocity() const { return slidingVelocity_; }
    /// x displacement of the y+1 image at local time t, in [0, L_x).
    double offset(double t) const {
        const double x = offsetAtZero_ + slidingVelocity_ * t, L = length_.x();
        // Within two box lengths (local times are short: the clock is rebased), x - L is exact (Sterbenz) and
        // equals fmod(x, L) bit for bit; fmod itself costs as much as a division, and this is asked for at
        // every prediction in a sheared box.
        if (x >= 0 && x < L) return x;
        if (x >= L && x < 2 * L) return x - L;
        const double d = std::fmod(x, L);
        return d < 0 ? d + L : d;
    }
    /// Shifts dr = r_i - r_j and dv = v_i - v_j to the image (nx, ny, nz) of j, given the current offset.
    /// The one place where images are applied: predictions and collisions round identically.
    void applyImage(Vec3& dr, Vec3& dv, int nx, int ny, int nz, double currentOffset) const {
        if (ny != 0) {
            dr.x() -= ny * currentOffset;
            dr.y() -= ny * length_.y();
            dv.x() -= ny * slidingVelocity_;
        }
        if (nx != 0) dr.x() -= nx * length_.x();
        if (nz != 0) dr.z() -= nz * length_.z();
    }
    /// Turns dr, dv into those of the nearest image of j at local time t.
    void minimumImage(Vec3& dr, Vec3& dv, double t) const {
        const int ny = nearestInt(dr.y() / length_.y());
        const double d = ny != 0 ? offset(t) : 0.0;
        const double x = dr.x() - ny * d;
        const int nx = nearestInt(x / length_.x());
        const int nz = nearestInt(dr.z() / length_.z());
        applyImage(dr, dv, nx, ny, nz, d);
    }
    /// int(std::rint(x)): with SSE2 one conversion, which rounds as rint does (in the current rounding mode);
    /// GCC's inline rint without SSE4.1 takes ~8 instructions.
    static int nearestInt(double x) {
#ifdef __SSE2__
        return _mm_cvtsd_si32(_mm_set_sd(x));
#else
        return int(std::rint(x));
#endif
    }
    /// Particle p, streamed to time t, leaves the box through the face of `axis` in `direction` (+1/-1):
    /// put it back inside, adjusting velocity for sliding images.
    void wrap(Particle& p, int axis, int direction, double t) const {
        if (axis == 1) {
            const double d = offset(t);
            p.r.y() -= direction * length_.y();
            p.r.x() -= direction * d;
            p.v.x() -= direction * slidingVelocity_;
            wrapInto(p.r.x(), length_.x());
        } else {
            p.r[axis] -= direction * length_[axis];
        }
    }
    void onRebase(double shift) override { offsetAtZero_ = offset(shift); }

protected:
    static void wrapInto(double& x, double L) {
        if (x >= L) x -= L;
        if (x < 0) x += L;
    }
    Vec3 length_ = Vec3::Ones();
    double slidingVelocity_ = 0;
    double offsetAtZero_ = 0;
};

// ---------------------------------------------------------------------------------------------------------
/// Image of a partner: offsets nx in [-2, 2] (sliding images can need two box lengths), ny and nz in
/// {-1, 0, 1}, packed in one byte.
struct ImageCode {
    /// Axis a's part of the code for offset n along it: a code is the sum of its three axes' parts.
    static constexpr int term(int axis, int n) { return axis == 0 ? n + 2 : axis == 1 ? 5 * (n + 1) : 15 * (n + 1); }
    static constexpr std::uint8_t pack(int nx, int ny, int nz) {
        return std::uint8_t(term(0, nx) + term(1, ny) + term(2, nz));
    }
    static constexpr std::uint8_t kPrimary = 2 + 5 + 15;
    static constexpr int nx(std::uint8_t c) { return c % 5 - 2; }
    static constexpr int ny(std::uint8_t c) { return (c / 5) % 3 - 1; }
    static constexpr int nz(std::uint8_t c) { return c / 15 - 1; }
};

/// What a neighbourhood hands the interaction for one prediction: partner ids and the image of each, in one
/// of two forms. A neighbourhood that keeps per-particle lists points `packed` at its own list (no copy:
/// entries are Candidates::pack(id, image), which limits such lists to 2^25 particles); one that gathers
/// from cells may pack them into a buffer of its own as well (CellList does), or fill `ids` and `images`.
/// The candidates of particle i may include i itself as a primary image (CellList's stencil rows are shared by
/// every particle of a cell): an interaction must find no event with itself (a pair at rest relative to itself
/// does not approach). Reused between predictions so the hot path does not allocate.
struct Candidates {
    static constexpr int kImageBits = 7;  ///< image codes are < 75
    static constexpr std::uint32_t kImageMask = (1u << kImageBits) - 1;
    static constexpr std::size_t kMaxPackedId = std::size_t(1) << (32 - kImageBits);
    static std::uint32_t pack(std::uint32_t id, std::uint8_t image) { return (id << kImageBits) | image; }
    static std::uint32_t idOf(std::uint32_t entry) { return entry >> kImageBits; }
    static std::uint8_t imageOf(std::uint32_t entry) { return std::uint8_t(entry & kImageMask); }

    std::vector<std::uint32_t> ids;
    std::vector<std::uint8_t> images;
    const std::uint32_t* packed = nullptr;  ///< if set: the candidates are packed[0 .. packedCount)
    std::uint32_t packedCount = 0;
    /// Pair events later than this are not wanted (the particle has an earlier event of its own, e.g. a cell
    /// crossing): an interaction may skip candidates that cannot collide by then. Set by the scheduler.
    double horizon = INFINITY;
    void clear() {
        ids.clear();
        images.clear();
        packed = nullptr;
        packedCount = 0;
    }
    void add(std::uint32_t id, std::uint8_t image) {
        ids.push_back(id);
        images.push_back(image);
    }
    /// Points at a list of packed entries owned by the neighbourhood (valid until it next changes).
    void view(const std::uint32_t* entries, std::uint32_t count) {
        packed = entries;
        packedCount = count;
    }
    std::size_t size() const { return packed ? packedCount : ids.size(); }
};

struct PairEvent {
    double time = INFINITY;
    std::uint32_t partner = UINT32_MAX;
};

/// Everything an output may want to know about one collision.
struct CollisionRecord {
    double time = 0;
    std::uint32_t i = 0, j = 0;
    Vec3 rij;                 ///< r_i - r_j at contact (nearest image)
    Vec3 viBefore, vjBefore;  ///< lab velocities
    Vec3 viAfter, vjAfter;
    Vec3 impulse;             ///< momentum given to i (j receives -impulse)
    double energyLoss = 0;    ///< kinetic energy lost, >= 0
    double normalSpeed2 = 0;  ///< (r_hat . v_ij)^2 before the collision
};

/// A velocity that a system event set outright (a thermostat's reset, a random kick): no collision, but a
/// change of the kinetic energy that outputs following it collision by collision must hear of.
struct KickRecord {
    double time = 0;
    std::uint32_t i = 0;
    Vec3 vBefore, vAfter;  ///< lab velocities
};

/// Pair interaction: predicts pair events from candidates and executes them.
class Interaction : public Plugin {
public:
    /// Largest distance at which two particles interact (sets the neighbourhood's cell size).
    virtual double range() const = 0;
    /// Factor on every diameter at local time `now` (1 but for spheres that grow): what overlap checks use.
    virtual double diameterScale(double /*now*/) const { return 1; }
    /// Earliest event of particle i (already streamed to `now`) with any of the candidates.
    virtual PairEvent predict(std::uint32_t i, const Candidates& c, double now) const = 0;
    /// Executes the event of i and j at `now`. Returns false if it turned out to be no collision (the pair
    /// was receding within round-off): nothing is changed then.
    virtual bool collide(std::uint32_t i, std::uint32_t j, double now, CollisionRecord& record) = 0;
    /// Whether predictions bring partners to `now` on parabolas when the dynamics accelerates (gravity); one
    /// that moves them on straight lines is refused in such scenes before a run.
    virtual bool followsAcceleration() const { return false; }
    /// Energy the interaction holds besides the translational kinetic energy (rotation, potential energy of
    /// steps), which collisions exchange with it: an energy balance counts it. O(N) at most: asked at a run's
    /// start and end, never per event.
    virtual double storedEnergy() const { return 0; }
};

// ---------------------------------------------------------------------------------------------------------
/// Finds candidate partners and owns its own per-particle events (e.g. cell crossings).
class Neighbourhood : public Plugin {
public:
    /// (Re)builds from the particle positions, or from the state `load` restored.
    virtual void build() = 0;
    virtual void gather(std::uint32_t i, double now, Candidates& out) const = 0;
    /// Time of particle i's next neighbourhood event; `data` is handed back to `execute`.
    virtual double nextEvent(std::uint32_t i, double now, std::uint32_t& data) const = 0;
    /// Executes it: the particle may be streamed and wrapped. Returns true if the velocity changed.
    virtual bool execute(std::uint32_t i, std::uint32_t data, double now) = 0;
    /// Whether its events follow particles on parabolas (a Dynamics with an acceleration); a run refuses a
    /// neighbourhood that does not under such a dynamics.
    virtual bool followsAcceleration() const { return false; }
    /// Per-particle state (e.g. cell membership) must be saved for exact continuation.
    virtual void saveParticleState(ptree& element) const = 0;
    virtual void loadParticleState(const ptree& element, const std::string& where) = 0;
    /// Drops saved per-particle state: the next build() starts from the positions.
    virtual void forgetParticleState() = 0;
    /// A hint that particle i's event comes soon: what gather and nextEvent will read of it may be fetched
    /// into the cache now (prefetches only: no effect on any result).
    virtual void prefetch(std::uint32_t /*i*/) const {}
    /// The second step of the same hint, an event or two later: what prefetch(i) fetched (i's candidates) may
    /// now be read, and the candidates' records fetched.
    virtual void prefetchCandidates(std::uint32_t /*i*/) const {}
    /// The same for candidates [from, from + count) of i only, so that a large system's look-ahead can spread
    /// its requests over an event (Scheduler::drainCandidatePrefetches). Returns how many candidates i has; 0
    /// means that this neighbourhood asked for all of them at once (the default, for from == 0).
    virtual std::uint32_t prefetchSomeCandidates(std::uint32_t i, std::uint32_t from, std::uint32_t /*count*/) const {
        if (from == 0) prefetchCandidates(i);
        return 0;
    }
};

// ---------------------------------------------------------------------------------------------------------
/// A local obstacle (walls): events of one particle at a time with something that is not a particle. A scene
/// without one pays nothing for the kind: the scheduler asks its locals only if it has any.
class Local : public Plugin {
public:
    /// Time (>= now) of particle i's next event with the obstacle, from the particle as stored (at its own
    /// time); `data` is handed back to execute. Infinite for none.
    virtual double nextEvent(std::uint32_t i, double now, std::uint32_t& data) const = 0;
    /// Executes it at `now` (the particle is streamed to now first). False if it turned out to be no event
    /// (the particle was moving away within round-off): nothing changed then. Else `record` holds the
    /// particle's velocities before and after, for the outputs that follow velocities (Output::onKick).
    virtual bool execute(std::uint32_t i, std::uint32_t data, double now, KickRecord& record) = 0;
    /// What a run cannot start from (a particle beyond or overlapping the obstacle), as a sentence naming the
    /// particle and the values; empty if nothing.
    virtual std::string problem() const { return ""; }
    /// Whether it keeps the particles from leaving along `axis` for good (walls across it): an acceleration
    /// along an axis that nothing confines is refused.
    virtual bool confines(int /*axis*/) const { return false; }
    /// A run starts at `now`: what the plugin reports (Plugin::report) is measured from here.
    virtual void onRunStart(double /*now*/) {}
};

// ---------------------------------------------------------------------------------------------------------
/// What a system event may do to the rest of the simulation.
class EventContext {
public:
    virtual ~EventContext() = default;
    /// Particle i's trajectory changed (it was streamed to now first): re-predict it.
    virtual void changed(std::uint32_t i) = 0;
    /// A collision the event performed itself (e.g. DSMC): counted and passed to the outputs.
    virtual void collision(const CollisionRecord& record) = 0;
    /// Particle i's velocity was set by the event (it was streamed to now first): re-predicted as after
    /// changed(i), and passed to the outputs with the Kicks hook.
    virtual void kick(const KickRecord& record) = 0;
};

/// An event of the whole system at a scheduled time (sampling tick, DSMC step, boundary bookkeeping).
class SystemEvent : public Plugin {
public:
    virtual double nextTime() const = 0;
    /// Runs the event at `now` (== nextTime()) and schedules the next one.
    virtual void fire(double now, EventContext& context) = 0;
};

// ---------------------------------------------------------------------------------------------------------
/// What an averaging output does with a start-up transient that it detects at the beginning of its run.
enum class StartUp {
    Counts,     ///< averaged, and the run is not steady because of it (a run's default)
    Discarded,  ///< left out of every average (`run --equilibrate auto`)
    /// The run continues a production whose start was judged already (`run --continues-production`, a
    /// sweep's later pieces): what looks like a start-up is a fluctuation of that state, averaged and not
    /// held against it. A drift still is.
    Continued,
};

struct RunInfo {
    std::uint64_t targetCollisions = 0;  ///< 0: none
    double targetTime = INFINITY;
    StartUp startUp = StartUp::Counts;
};

/// A file an output writes in a run. `append`: the run adds to what the file holds (a continued trajectory);
/// otherwise the run writes it whole, and `run` refuses to replace an existing one without --force.
struct OutputFile {
    std::string path;
    bool append = false;
};

/// Measures and reports. Hooks that a plugin does not ask for are never called.
class Output : public Plugin {
public:
    /// Prefetches: the output keeps per-particle state that onCollision reads at random, and asks for it in
    /// prefetch() (an output without the hook is never called there: it costs the look-ahead nothing).
    /// Kicks: the output follows the velocities between samples (a kinetic tensor kept up to date collision by
    /// collision) and hears of every velocity a system event sets (onKick).
    enum Hook : unsigned { Collisions = 1, Samples = 2, Prefetches = 4, Kicks = 8 };
    virtual unsigned hooks() const = 0;
    /// With the Prefetches hook: particle i may collide a few events from now (the scheduler's look-ahead calls
    /// this for both particles of each pair event two buckets ahead). Only prefetch instructions belong here:
    /// the event may still turn out stale.
    virtual void prefetch(std::uint32_t /*i*/) const {}
    virtual void onRunStart(double /*now*/, const RunInfo&) {}
    virtual void onCollision(const CollisionRecord&) {}
    /// With the Kicks hook: a system event set a particle's velocity (EventContext::kick).
    virtual void onKick(const KickRecord&) {}
    /// Interval for the Samples hook (local time); particles are read with positionAt(now), not moved.
    virtual double sampleInterval() const { return INFINITY; }
    virtual void onSample(double /*now*/) {}
    virtual void onRunEnd(double now, Results& results) = 0;
    virtual void onReset() {}
    /// Asked once before a run: the files it will write, so that `run` checks them all (folders, existing
    /// files, two outputs on one path) before anything runs; the answer fixes what the run writes.
    /// `continuing`: the output comes with a state that has run before, so the files of that run are there
    /// to be appended to or left alone (written under a per-run name).
    virtual std::vector<OutputFile> plannedFiles(bool /*continuing*/) { return {}; }
};

}  // namespace ricochet
