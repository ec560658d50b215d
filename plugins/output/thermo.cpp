// Output "Thermo": temperature, pressure tensor (kinetic + collisional), compressibility factor, mean free
// time and path, with block-averaged errors. Time integrals are exact and O(1) per collision: the peculiar
// kinetic tensor only changes at collisions and (under shear) evolves in closed form between them.
#include "ricochet/block_average.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"
#include "ricochet/system.hpp"

#include <cmath>

namespace ricochet {

class Thermo : public Output {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Output", "Thermo", "Temperature, pressure tensor, Z, mean free time and path.")
                .integer("block_collisions", "0", "collisions per averaging block (0: 5 per particle)", 0);
        return schema;
    }

    Thermo(const Config& config, System& system) : sys_(system), block_(config.integer("block_collisions")) {}

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override { out.set("block_collisions", block_); }
    unsigned hooks() const override { return Collisions; }

    void onRunStart(double now, const RunInfo&) override {
        blockSize_ = block_ > 0 ? std::uint64_t(block_) : 5 * sys_.size();
        stats_.resize(kSums);
        lastTime_ = now;
        K_ = sys_.kineticTensor(now);
        energyStart_ = 0.5 * K_.trace();
        momentumStart_ = sys_.totalMomentum();
        flightStart_.assign(sys_.size(), NAN);
        inBlock_ = 0;
    }

    void onRebase(double shift) override {
        lastTime_ -= shift;
        for (double& t : flightStart_) t -= shift;
    }

    void onCollision(const CollisionRecord& c) override {
        advanceTo(c.time);
        const Dynamics& dyn = *sys_.dynamics;
        const Particle& pi = sys_.particles[c.i];
        const Particle& pj = sys_.particles[c.j];
        const double mi = sys_.species[pi.species].mass, mj = sys_.species[pj.species].mass;
        const Vec3 Vi0 = dyn.peculiar(c.viBefore, pi.r), Vi1 = dyn.peculiar(c.viAfter, pi.r);
        const Vec3 Vj0 = dyn.peculiar(c.vjBefore, pj.r), Vj1 = dyn.peculiar(c.vjAfter, pj.r);
        K_ += mi * (Vi1 * Vi1.transpose() - Vi0 * Vi0.transpose()) + mj * (Vj1 * Vj1.transpose() - Vj0 * Vj0.transpose());
        const Mat3 virial = c.rij * c.impulse.transpose();
        for (int k = 0; k < 9; ++k) stats_[kVirial + k] += virial.data()[k];
        stats_[kCollisions] += 1;
        stats_[kEnergyLoss] += c.energyLoss;
        endFlight(c.i, Vi0, c.time);
        endFlight(c.j, Vj0, c.time);
        if (++inBlock_ >= blockSize_) {
            stats_.closeBlock();
            inBlock_ = 0;
            K_ = sys_.kineticTensor(c.time);  // drop accumulated round-off once per block
        }
    }

    void onRunEnd(double now, Results& results) override {
        advanceTo(now);
        const double n = double(sys_.size()), volume = sys_.volume();
        auto derive = [n, volume](const std::vector<double>& s) {
            std::vector<double> out(kDerived, NAN);
            const double tau = s[kDuration];
            if (!(tau > 0)) return out;
            Mat3 P;
            for (int k = 0; k < 9; ++k) P.data()[k] = (s[kKinetic + k] + s[kVirial + k]) / (tau * volume);
            const double T = (s[kKinetic] + s[kKinetic + 4] + s[kKinetic + 8]) / (3 * n * tau);
            const double p = P.trace() / 3;
            out[0] = T;
            out[1] = p;
            out[2] = p / (n / volume * T);
            out[3] = s[kCollisions] > 0 ? tau * n / (2 * s[kCollisions]) : NAN;
            out[4] = s[kFlights] > 0 ? s[kPath] / s[kFlights] : NAN;
            out[5] = s[kCollisions] > 0 ? s[kEnergyLoss] / s[kCollisions] : NAN;
            for (int k = 0; k < 9; ++k) out[6 + k] = P.data()[k];
            return out;
        };
        const auto e = stats_.estimate(derive);
        const char* names[] = {"temperature", "pressure", "compressibility_factor", "mean_free_time", "mean_free_path",
                               "energy_loss_per_collision"};
        for (int k = 0; k < 6; ++k) results.scalar("Thermo", names[k], e.value[k], e.error[k]);
        Mat3 P, Perr;
        for (int k = 0; k < 9; ++k) P.data()[k] = e.value[6 + k], Perr.data()[k] = e.error[6 + k];
        results.matrix("Thermo", "pressure_tensor", P, Perr);
        results.scalar("Thermo", "blocks", double(stats_.blocks()));
        const Mat3 K = sys_.kineticTensor(now);
        results.scalar("Thermo", "energy_relative_change", (0.5 * K.trace() - energyStart_) / energyStart_);
        const Vec3 P1 = sys_.totalMomentum();
        results.scalar("Thermo", "momentum_change", (P1 - momentumStart_).norm());
    }

    void onReset() override { stats_.clear(); }

private:
    enum Sum : std::size_t { kDuration = 0, kKinetic = 1, kVirial = 10, kCollisions = 19, kPath = 20, kFlights = 21,
                             kEnergyLoss = 22, kSums = 23 };
    static constexpr std::size_t kDerived = 15;

    void advanceTo(double t) {
        const double tau = t - lastTime_;
        if (tau <= 0) return;
        Mat3 integral = Mat3::Zero();
        sys_.dynamics->advanceKinetic(K_, tau, integral);
        for (int k = 0; k < 9; ++k) stats_[kKinetic + k] += integral.data()[k];
        stats_[kDuration] += tau;
        lastTime_ = t;
    }

    void endFlight(std::uint32_t i, const Vec3& V, double t) {
        double& start = flightStart_[i];
        if (!std::isnan(start)) {
            stats_[kPath] += sys_.dynamics->flightLength(V, t - start);
            stats_[kFlights] += 1;
        }
        start = t;
    }

    System& sys_;
    long long block_;
    std::uint64_t blockSize_ = 1, inBlock_ = 0;
    BlockAverage stats_;
    double lastTime_ = 0;
    Mat3 K_ = Mat3::Zero();
    double energyStart_ = 0;
    Vec3 momentumStart_ = Vec3::Zero();
    std::vector<double> flightStart_;
};

RICOCHET_REGISTER_PLUGIN(Output, Thermo)

}  // namespace ricochet
