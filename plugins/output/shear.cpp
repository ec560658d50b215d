// Output "Shear": the observables of sheared granular flow, all from peculiar velocities.
// Viscosity is measured two ways, from the shear stress and from the energy dissipation rate; in a steady
// state they are the same quantity. What is averaged is judged for stationarity (stationarity.hpp): a run
// whose granular temperature or pressure drifts, or whose average includes a start-up transient, is reported
// as not steady and its viscosities are withheld (e.g. elastic spheres under shear heat up without end).
#include "flow_statistics.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"
#include "ricochet/text_util.hpp"

namespace ricochet {

class Shear : public Output {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Output", "Shear",
                         "Sheared-flow observables: temperature, anisotropy, stress, two viscosities, normal stresses.")
                .integer("block_collisions", "0", "collisions per averaging block (0: 5 per particle)", 0)
                .real("steady_tolerance", "0.02", "",
                      "largest relative change of temperature or pressure (between the averaged window's halves, "
                      "or of a start-up against the rest) still called steady whatever its significance",
                      0);
        return schema;
    }

    Shear(const Config& config, const System& system)
        : sys_(system),
          block_(config.integer("block_collisions")),
          tolerance_(config.real("steady_tolerance")),
          flow_(system) {
        if (sys_.dynamics->shearRate() <= 0)
            throw InputError(config.where() +
                             ": the Shear output needs sheared dynamics (SLLOD with a LeesEdwards boundary)");
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("block_collisions", block_).set("steady_tolerance", tolerance_);
    }
    unsigned hooks() const override { return Collisions | Prefetches; }
    void prefetch(std::uint32_t i) const override { flow_.prefetch(i); }

    void onRunStart(double now, const RunInfo& info) override {
        flow_.start(now, std::uint64_t(block_));
        startUp_ = info.startUp;
    }
    void onRebase(double shift) override { flow_.rebase(shift); }
    void onCollision(const CollisionRecord& c) override { flow_.collision(c); }
    void onReset() override { flow_.reset(); }

    void onRunEnd(double now, Results& results) override {
        flow_.advanceTo(now);
        const double g = sys_.dynamics->shearRate(), density = sys_.numberDensity(), volume = sys_.volume();
        double totalMass = 0;
        for (const auto& p : sys_.particles) totalMass += sys_.species[p.species].mass;
        auto derive = [&](const std::vector<double>& s) {
            const auto a = flow_.averages(s);
            const Mat3& P = a.pressure;
            const double p = P.trace() / 3;
            const Vec3 v2 = a.kinetic.diagonal() / totalMass;
            return std::vector<double>{a.temperature,
                                       v2.x(),
                                       v2.y(),
                                       v2.z(),
                                       v2.y() / v2.x(),
                                       v2.z() / v2.x(),
                                       p,
                                       p / (density * a.temperature),
                                       -P(0, 1) / g,
                                       a.dissipationRate / (g * g * volume),
                                       -(P(0, 0) - P(1, 1)) / (2 * g),
                                       -(P(2, 2) - 0.5 * (P(0, 0) + P(1, 1))) / (2 * g),
                                       a.meanFreeTime,
                                       a.meanFreePath,
                                       a.energyLossPerCollision,
                                       P(0, 0),
                                       P(0, 1),
                                       P(0, 2),
                                       P(1, 0),
                                       P(1, 1),
                                       P(1, 2),
                                       P(2, 0),
                                       P(2, 1),
                                       P(2, 2)};
        };
        StationarityOptions options;
        options.tolerance = tolerance_;
        const auto w = flow_.window(derive, {0, 6}, {"granular temperature", "pressure"}, startUp_, options);
        const auto e = flow_.blocks().estimate(derive, w.firstBlock);
        const bool steady = w.steady;

        const char* scalars[] = {"temperature",
                                 nullptr,
                                 nullptr,
                                 nullptr,
                                 "v2_ratio_yx",
                                 "v2_ratio_zx",
                                 "pressure",
                                 "compressibility_factor",
                                 "viscosity_stress",
                                 "viscosity_dissipation",
                                 "normal_stress_in_plane",
                                 "normal_stress_out_of_plane",
                                 "mean_free_time",
                                 "mean_free_path",
                                 "energy_loss_per_collision"};
        for (int k = 0; k < 15; ++k) {
            if (!scalars[k]) continue;
            const bool rheology = k >= 8 && k <= 11;
            results.scalar("Shear", scalars[k], steady || !rheology ? e.value[k] : NAN,
                           steady || !rheology ? e.error[k] : NAN);
        }
        for (const char* name : {"temperature", "pressure", "compressibility_factor", "v2_ratio_yx", "v2_ratio_zx",
                                 "viscosity_stress", "viscosity_dissipation", "normal_stress_in_plane",
                                 "normal_stress_out_of_plane", "mean_free_time", "mean_free_path"})
            results.markHeadline("Shear", name);
        results.vector("Shear", "v2", {e.value[1], e.value[2], e.value[3]}, {e.error[1], e.error[2], e.error[3]});
        Mat3 P, Perr;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) P(a, b) = e.value[15 + 3 * a + b], Perr(a, b) = e.error[15 + 3 * a + b];
        results.matrix("Shear", "pressure_tensor", P, Perr);
        results.scalar("Shear", "shear_rate", g);
        results.scalar("Shear", "temperature_drift", w.judgement.each[0].drift);
        flow_.reportWindow(results, "Shear", w);
        if (!steady)
            results.text("Shear", "warning",
                         "no steady state: " + w.reason +
                             "; viscosities withheld (equilibrate longer, or alpha = 1 heats "
                             "without end)");
    }

private:
    const System& sys_;
    long long block_;
    double tolerance_;
    FlowStatistics flow_;
    StartUp startUp_ = StartUp::Counts;
};

RICOCHET_REGISTER_PLUGIN(Output, Shear)

}  // namespace ricochet
