// Output "Thermo": temperature, pressure tensor (kinetic + collisional), compressibility factor, mean free
// time and path, with block-averaged errors. Exact, O(1) per collision (see flow_statistics.hpp).
#include "flow_statistics.hpp"

#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"

namespace ricochet {

class Thermo : public Output {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Output", "Thermo", "Temperature, pressure tensor, Z, mean free time and path.")
                .integer("block_collisions", "0", "collisions per averaging block (0: 5 per particle)", 0);
        return schema;
    }

    Thermo(const Config& config, const System& system)
        : sys_(system), block_(config.integer("block_collisions")), flow_(system) {}

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override { out.set("block_collisions", block_); }
    unsigned hooks() const override { return Collisions | Prefetches; }
    void prefetch(std::uint32_t i) const override { flow_.prefetch(i); }

    void onRunStart(double now, const RunInfo&) override {
        flow_.start(now, std::uint64_t(block_));
        energyStart_ = 0.5 * sys_.kineticTensor(now).trace();
        momentumStart_ = sys_.totalMomentum();
    }
    void onRebase(double shift) override { flow_.rebase(shift); }
    void onCollision(const CollisionRecord& c) override { flow_.collision(c); }
    void onReset() override { flow_.reset(); }

    void onRunEnd(double now, Results& results) override {
        flow_.advanceTo(now);
        const double density = sys_.numberDensity();
        auto derive = [this, density](const std::vector<double>& s) {
            const auto a = flow_.averages(s);
            const double p = a.pressure.trace() / 3;
            std::vector<double> out{a.temperature, p, p / (density * a.temperature), a.meanFreeTime, a.meanFreePath,
                                    a.energyLossPerCollision};
            out.insert(out.end(), a.pressure.data(), a.pressure.data() + 9);
            return out;
        };
        const auto e = flow_.blocks().estimate(derive);
        const char* names[] = {"temperature", "pressure", "compressibility_factor", "mean_free_time", "mean_free_path",
                               "energy_loss_per_collision"};
        for (int k = 0; k < 6; ++k) results.scalar("Thermo", names[k], e.value[k], e.error[k]);
        Mat3 P, Perr;
        for (int k = 0; k < 9; ++k) P.data()[k] = e.value[6 + k], Perr.data()[k] = e.error[6 + k];
        results.matrix("Thermo", "pressure_tensor", P, Perr);
        results.scalar("Thermo", "blocks", double(flow_.blocks().blocks()));
        const double energy = 0.5 * sys_.kineticTensor(now).trace();
        results.scalar("Thermo", "energy_relative_change", (energy - energyStart_) / energyStart_);
        results.scalar("Thermo", "momentum_change", (sys_.totalMomentum() - momentumStart_).norm());
    }

private:
    const System& sys_;
    long long block_;
    FlowStatistics flow_;
    double energyStart_ = 0;
    Vec3 momentumStart_ = Vec3::Zero();
};

RICOCHET_REGISTER_PLUGIN(Output, Thermo)

}  // namespace ricochet
