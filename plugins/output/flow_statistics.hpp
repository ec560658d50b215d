#pragma once
// Time averages shared by the Thermo and Shear outputs: peculiar kinetic tensor (integrated exactly between
// collisions through the dynamics), collisional virial, collisions, energy lost and free flights, kept per
// block for error estimates. O(1) per collision; the kinetic tensor is recomputed from the particles once
// per block so round-off cannot accumulate.
#include "ricochet/block_average.hpp"
#include "ricochet/results.hpp"
#include "ricochet/stationarity.hpp"
#include "ricochet/system.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace ricochet {

class FlowStatistics {
public:
    enum Sum : std::size_t {
        kDuration = 0,
        kKinetic = 1,
        kVirial = 10,
        kCollisions = 19,
        kPath = 20,
        kFlights = 21,
        kEnergyLoss = 22,
        kNormalEnergy = 23,
        kSums = 24
    };

    /// The quantities every flow output derives from one block (or the totals).
    struct Averages {
        double duration = 0, temperature = NAN, collisions = 0;
        Mat3 kinetic = Mat3::Constant(NAN);   ///< time average of sum m V V
        Mat3 pressure = Mat3::Constant(NAN);  ///< kinetic + collisional, per volume
        double meanFreeTime = NAN, meanFreePath = NAN, energyLossPerCollision = NAN, dissipationRate = NAN;
        /// Energy lost over the normal kinetic energy of approach, (mu/2)(r.v)^2: 1 - alpha^2 for a constant
        /// coefficient of restitution alpha.
        double lossFraction = NAN;
    };

    /// The part of the run an output averages, and whether it is a steady state (stationarity.hpp).
    struct Window {
        std::size_t firstBlock = 0;      ///< blocks before it are left out of every average
        bool includesTransient = false;  ///< a detected start-up is averaged and counts against steadiness
        JointStationarity judgement;
        bool steady = false;
        std::string reason;  ///< why not steady, in words
    };

    explicit FlowStatistics(const System& system) : sys_(system) {}

    void start(double now, std::uint64_t blockCollisions) {
        blockSize_ = blockCollisions > 0 ? blockCollisions : 5 * sys_.size();
        stats_.resize(kSums);
        blockEnds_.clear();
        startTime_ = sys_.timeOrigin + now;
        lastTime_ = now;
        K_ = sys_.kineticTensor(now);
        followMomentum(now);
        flightStart_.assign(sys_.size(), NAN);
        inBlock_ = 0;
    }

    void rebase(double shift) {
        lastTime_ -= shift;
        for (double& t : flightStart_) t -= shift;
    }

    void advanceTo(double t) {
        const double tau = t - lastTime_;
        if (tau <= 0) return;
        Mat3 integral = Mat3::Zero();
        if (accelerated_) advanceUnderAcceleration(tau, integral);
        else sys_.dynamics->advanceKinetic(K_, tau, integral);
        double* s = stats_.sums();
        for (int k = 0; k < 9; ++k) s[kKinetic + k] += integral.data()[k];
        s[kDuration] += tau;
        lastTime_ = t;
    }

    void collision(const CollisionRecord& c) {
        advanceTo(c.time);
        const Dynamics& dyn = *sys_.dynamics;
        const Particle& pi = sys_.particles[c.i];
        const Particle& pj = sys_.particles[c.j];
        const double mi = sys_.species[pi.species].mass, mj = sys_.species[pj.species].mass;
        const Vec3 Vi0 = dyn.peculiar(c.viBefore, pi.r), Vi1 = dyn.peculiar(c.viAfter, pi.r);
        const Vec3 Vj0 = dyn.peculiar(c.vjBefore, pj.r), Vj1 = dyn.peculiar(c.vjAfter, pj.r);
        addKineticChange(mi, Vi0, Vi1, mj, Vj0, Vj1);
        double* s = stats_.sums();
        for (int b = 0; b < 3; ++b)
            for (int a = 0; a < 3; ++a) s[kVirial + 3 * b + a] += c.rij[a] * c.impulse[b];  // r_ij J^T, column-major
        s[kCollisions] += 1;
        s[kEnergyLoss] += c.energyLoss;
        s[kNormalEnergy] += 0.5 * mi * mj / (mi + mj) * c.normalSpeed2;
        endFlight(c.i, Vi0, c.time);
        endFlight(c.j, Vj0, c.time);
        if (++inBlock_ >= blockSize_) closeBlock(c.time);
    }

    /// A velocity set by a system event: the kinetic tensor follows it; the free flight goes on (its path so far
    /// is added now, at the old velocity, and the flight is counted when it ends in a collision).
    void kick(const KickRecord& k) {
        advanceTo(k.time);
        const Dynamics& dyn = *sys_.dynamics;
        const Particle& p = sys_.particles[k.i];
        const Vec3 V0 = dyn.peculiar(k.vBefore, p.r), V1 = dyn.peculiar(k.vAfter, p.r);
        addKineticChange(sys_.species[p.species].mass, V0, V1, 0, Vec3::Zero(), Vec3::Zero());
        if (accelerated_) P_ += sys_.species[p.species].mass * (k.vAfter - k.vBefore);
        double& begin = flightStart_[k.i];
        if (!std::isnan(begin)) {
            stats_.sums()[kPath] += dyn.flightLength(V0, k.time - begin);
            begin = k.time;
        }
    }

    /// Ends the current block at local time t (after advanceTo(t)).
    void closeBlock(double t) {
        stats_.closeBlock();
        blockEnds_.push_back(sys_.timeOrigin + t);
        inBlock_ = 0;
        K_ = sys_.kineticTensor(t);
        followMomentum(t);
    }

    /// The flights' starts are read at random: one line each from beyond L2 at N = 32 000, which the collision
    /// waited for (half its time) until the look-ahead asked for them.
    void prefetch(std::uint32_t i) const { __builtin_prefetch(flightStart_.data() + i, 1); }

private:
    /// Under a constant acceleration g every velocity moves on as v + g s between events, so K = sum m v v^T
    /// needs the total momentum P (collisions keep it; kicks, such as wall collisions, change it) and mass M.
    void followMomentum(double t) {
        accelerated_ = sys_.dynamics->accelerated();
        if (!accelerated_) return;
        P_ = Vec3::Zero();
        mass_ = 0;
        for (const Particle& p : sys_.particles) {
            const double m = sys_.species[p.species].mass;
            P_ += m * sys_.dynamics->velocityAt(p, t);
            mass_ += m;
        }
    }
    /// K(s) = K + s (P g^T + g P^T) + s^2 M g g^T over s in [0, tau]: its exact integral, and K, P at tau.
    void advanceUnderAcceleration(double tau, Mat3& integral) {
        const Vec3& g = sys_.dynamics->acceleration();
        const Mat3 cross = P_ * g.transpose() + g * P_.transpose(), square = mass_ * g * g.transpose();
        integral += K_ * tau + cross * (tau * tau / 2) + square * (tau * tau * tau / 3);
        K_ += cross * tau + square * (tau * tau);
        P_ += mass_ * g * tau;
    }

public:
    void reset() {
        stats_.clear();
        blockEnds_.clear();
        startTime_ = sys_.timeOrigin + lastTime_;
    }
    const BlockAverage& blocks() const { return stats_; }
    /// Simulated time at which the averages start (the run's start, or where statistics were reset).
    double startTime() const { return startTime_; }
    /// Simulated time at the end of each closed block.
    const std::vector<double>& blockEnds() const { return blockEnds_; }

    /// Judges the series of `keys` of derive(block sums) (named `names` in the reason): the averaging window
    /// starts after a detected start-up if it is discarded, at the first block otherwise.
    template <class Derive>
    Window window(const Derive& derive, const std::vector<std::size_t>& keys, const std::vector<std::string>& names,
                  StartUp startUp, const StationarityOptions& options) const {
        std::vector<std::vector<double>> series(keys.size());
        for (const auto& block : stats_.blockSums()) {
            const auto values = derive(block);
            for (std::size_t k = 0; k < keys.size(); ++k) series[k].push_back(values[keys[k]]);
        }
        Window w;
        w.judgement = judgeStationarity(series, options);
        w.firstBlock = startUp == StartUp::Discarded ? w.judgement.start : 0;
        w.includesTransient = startUp == StartUp::Counts;
        w.steady = w.judgement.steady(w.includesTransient);
        w.reason = w.judgement.reason(names, w.includesTransient);
        return w;
    }

    /// What every averaging output reports of its window: where it starts, what it left out, whether it is
    /// steady.
    void reportWindow(Results& results, const std::string& section, const Window& w) const {
        double discarded = 0;
        for (std::size_t b = 0; b < w.firstBlock; ++b) discarded += stats_.blockSums()[b][kCollisions];
        results.scalar(section, "steady_state", w.steady ? 1 : 0);
        results.scalar(section, "window_start_time", w.firstBlock > 0 ? blockEnds_[w.firstBlock - 1] : startTime_);
        results.scalar(section, "discarded_collisions", discarded);
        results.scalar(section, "averaged_collisions", stats_.totals(w.firstBlock)[kCollisions]);
        results.scalar(section, "transient_collisions", transientCollisions(w));
        results.scalar(section, "blocks", double(stats_.blocks() - w.firstBlock));
    }

    /// Collisions before the detected start of the steady part (0 when none was found).
    double transientCollisions(const Window& w) const {
        double n = 0;
        for (std::size_t b = 0; b < w.judgement.start; ++b) n += stats_.blockSums()[b][kCollisions];
        return n;
    }

    Averages averages(const std::vector<double>& s) const {
        Averages a;
        a.duration = s[kDuration];
        a.collisions = s[kCollisions];
        if (!(a.duration > 0)) return a;
        const double n = double(sys_.size()), volume = sys_.volume();
        for (int k = 0; k < 9; ++k) {
            a.kinetic.data()[k] = s[kKinetic + k] / a.duration;
            a.pressure.data()[k] = (s[kKinetic + k] + s[kVirial + k]) / (a.duration * volume);
        }
        a.temperature = a.kinetic.trace() / (3 * n);
        if (a.collisions > 0) {
            a.meanFreeTime = a.duration * n / (2 * a.collisions);
            a.energyLossPerCollision = s[kEnergyLoss] / a.collisions;
        }
        if (s[kFlights] > 0) a.meanFreePath = s[kPath] / s[kFlights];
        a.dissipationRate = s[kEnergyLoss] / a.duration;
        if (s[kNormalEnergy] > 0) a.lossFraction = s[kEnergyLoss] / s[kNormalEnergy];
        return a;
    }

private:
    /// K += m_i (V_i1 V_i1^T - V_i0 V_i0^T) + m_j (...), six elements computed and mirrored: the same bits as
    /// the 3 x 3 expression (a product commutes exactly), which Eigen left as a loop of ~200 instructions.
    void addKineticChange(double mi, const Vec3& Vi0, const Vec3& Vi1, double mj, const Vec3& Vj0, const Vec3& Vj1) {
        for (int b = 0; b < 3; ++b)
            for (int a = b; a < 3; ++a) {
                const double d = mi * (Vi1[a] * Vi1[b] - Vi0[a] * Vi0[b]) + mj * (Vj1[a] * Vj1[b] - Vj0[a] * Vj0[b]);
                K_(a, b) += d;
                if (a != b) K_(b, a) += d;
            }
    }

    void endFlight(std::uint32_t i, const Vec3& V, double t) {
        double& begin = flightStart_[i];
        if (!std::isnan(begin)) {
            double* s = stats_.sums();
            s[kPath] += sys_.dynamics->flightLength(V, t - begin);
            s[kFlights] += 1;
        }
        begin = t;
    }

    const System& sys_;
    std::uint64_t blockSize_ = 1, inBlock_ = 0;
    BlockAverage stats_;
    double lastTime_ = 0;
    double startTime_ = 0;
    std::vector<double> blockEnds_;
    Mat3 K_ = Mat3::Zero();
    Vec3 P_ = Vec3::Zero();  ///< total momentum, followed under an acceleration only
    double mass_ = 0;
    bool accelerated_ = false;
    std::vector<double> flightStart_;
};

}  // namespace ricochet
