// Output "Thermo": temperature, pressure tensor (kinetic + collisional), compressibility factor, mean free
// time and path, with block-averaged errors. Exact, O(1) per collision (see flow_statistics.hpp).
// What is averaged is judged for stationarity (stationarity.hpp). An inelastic system that nothing drives
// cools: that is reported as cooling, with the Haff time fitted to the run and the Enskog prediction, never
// as a state. A system that something else puts energy into (a thermostat, a driving: the kinetic energy at
// the end is not the start's minus the collisions' losses) reports that power as energy_input_rate and is
// judged steady or not like any other.
#include "flow_statistics.hpp"

#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"

#include <cstdio>

namespace ricochet {

namespace {

/// Least-squares line y = a + b x weighted by 1/y^2 (equal relative errors), with the variances and
/// covariance of a and b.
struct LineFit {
    double a = NAN, b = NAN, varA = NAN, varB = NAN, covAB = NAN;
};

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
    LineFit f;
    if (x.size() < 3) return f;
    double sw = 0, sx = 0, sy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        const double w = 1 / (y[k] * y[k]);
        sw += w, sx += w * x[k], sy += w * y[k];
    }
    const double mx = sx / sw, my = sy / sw;
    double sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        const double w = 1 / (y[k] * y[k]);
        sxx += w * (x[k] - mx) * (x[k] - mx), sxy += w * (x[k] - mx) * (y[k] - my);
    }
    if (!(sxx > 0)) return f;
    f.b = sxy / sxx;
    f.a = my - f.b * mx;
    double residual = 0;
    for (std::size_t k = 0; k < x.size(); ++k) residual += std::pow((y[k] - f.a - f.b * x[k]) / y[k], 2);
    const double s2 = residual / double(x.size() - 2);
    f.varB = s2 / sxx;
    f.varA = s2 * (1 / sw + mx * mx / sxx);
    f.covAB = -mx * s2 / sxx;
    return f;
}

}  // namespace

class Thermo : public Output {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Output", "Thermo", "Temperature, pressure tensor, Z, mean free time and path.")
                .integer("block_collisions", "0", "collisions per averaging block (0: 5 per particle)", 0)
                .real("steady_tolerance", "0.02", "",
                      "largest relative change of temperature or pressure (between the averaged window's halves, "
                      "or of a start-up against the rest) still called steady whatever its significance",
                      0);
        return schema;
    }

    Thermo(const Config& config, const System& system)
        : sys_(system),
          block_(config.integer("block_collisions")),
          tolerance_(config.real("steady_tolerance")),
          flow_(system) {}

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("block_collisions", block_).set("steady_tolerance", tolerance_);
    }
    unsigned hooks() const override { return Collisions | Prefetches | Kicks; }
    void prefetch(std::uint32_t i) const override { flow_.prefetch(i); }

    void onRunStart(double now, const RunInfo& info) override {
        flow_.start(now, std::uint64_t(block_));
        startUp_ = info.startUp;
        kineticStart_ = 0.5 * sys_.kineticTensor(now).trace();
        energyStart_ = energyAt(now);
        startTime_ = sys_.timeOrigin + now;
        lost_ = 0;
        momentumStart_ = sys_.totalMomentum();
    }
    void onRebase(double shift) override { flow_.rebase(shift); }
    void onCollision(const CollisionRecord& c) override {
        flow_.collision(c);
        lost_ += c.energyLoss;
    }
    void onKick(const KickRecord& k) override { flow_.kick(k); }
    void onReset() override { flow_.reset(); }

    void onRunEnd(double now, Results& results) override {
        flow_.advanceTo(now);
        const double density = sys_.numberDensity();
        auto derive = [this, density](const std::vector<double>& s) {
            const auto a = flow_.averages(s);
            const double p = a.pressure.trace() / 3;
            std::vector<double> out{a.temperature,
                                    p,
                                    p / (density * a.temperature),
                                    a.meanFreeTime,
                                    a.meanFreePath,
                                    a.energyLossPerCollision,
                                    a.dissipationRate};
            out.insert(out.end(), a.pressure.data(), a.pressure.data() + 9);
            return out;
        };
        StationarityOptions options;
        options.tolerance = tolerance_;
        const auto w = flow_.window(derive, {0, 1}, {"temperature", "pressure"}, startUp_, options);
        const auto e = flow_.blocks().estimate(derive, w.firstBlock);
        const char* names[] = {"temperature",     "pressure",       "compressibility_factor",
                               "mean_free_time",  "mean_free_path", "energy_loss_per_collision",
                               "dissipation_rate"};
        constexpr int kNamed = 7;
        for (int k = 0; k < kNamed; ++k) results.scalar("Thermo", names[k], e.value[k], e.error[k]);
        // All but the energy loss and its rate; between walls, the pair virial over the whole box is not the
        // pressure (the walls' impulses and the gap beside them are missing): the walls report theirs.
        const bool walled = !sys_.locals.empty();
        for (int k = 0; k < 5; ++k)
            if (!walled || (k != 1 && k != 2)) results.markHeadline("Thermo", names[k]);
        if (walled)
            results.text("Thermo", "note",
                         "pressure and compressibility_factor are the pair virial over the whole box: between walls, "
                         "the pressure is the walls' own (pressure_* of their section)");
        Mat3 P, Perr;
        for (int k = 0; k < 9; ++k) P.data()[k] = e.value[kNamed + k], Perr.data()[k] = e.error[kNamed + k];
        results.matrix("Thermo", "pressure_tensor", P, Perr);
        flow_.reportWindow(results, "Thermo", w);
        const double energy = energyAt(now);
        results.scalar("Thermo", "energy_relative_change", (energy - energyStart_) / kineticStart_);
        if (sys_.dynamics->accelerated()) results.scalar("Thermo", "potential_energy", sys_.potentialEnergy(now));
        results.scalar("Thermo", "momentum_change", (sys_.totalMomentum() - momentumStart_).norm());
        const double duration = sys_.simTime() - startTime_;
        if (isDriven(energy) && duration > 0)
            results.scalar("Thermo", "energy_input_rate", (energy - energyStart_ + lost_) / duration);
        const bool cooling = !isDriven(energy) && isCooling(w);
        results.scalar("Thermo", "cooling", cooling ? 1 : 0);
        if (cooling) reportCooling(results);
        else if (!w.steady) results.text("Thermo", "warning", "no steady state: " + w.reason);
    }

private:
    /// Kinetic energy, with what the interaction stores (rotation, steps) and under gravity the potential energy
    /// -sum m g . r: what an elastic system conserves.
    double energyAt(double now) const {
        const double energy = 0.5 * sys_.kineticTensor(now).trace() + sys_.interaction->storedEnergy();
        return sys_.dynamics->accelerated() ? energy + sys_.potentialEnergy(now) : energy;
    }

    /// Something other than the collisions changed the kinetic energy in this run (a thermostat, a driving): the
    /// energy at the end is not the start's minus what the collisions took, by more than round-off.
    bool isDriven(double energy) const {
        const double input = energy - energyStart_ + lost_;
        return std::abs(input) > kDrivenFraction * (kineticStart_ + lost_);
    }

    /// Energy goes out in collisions and nothing puts it back (no shear), and the temperature falls.
    bool isCooling(const FlowStatistics::Window& w) const {
        if (sys_.dynamics->shearRate() != 0 || w.judgement.each.empty()) return false;
        const auto totals = flow_.averages(flow_.blocks().totals());
        if (!(totals.dissipationRate > 0)) return false;
        return w.judgement.each[0].falls();
    }

    /// Haff's law T(t) = T0 / (1 + (t - t_s)/t0)^2 fitted to the blocks as 1/sqrt(T) linear in t, and the
    /// Enskog prediction t0 = 2 / zeta(T0), zeta = (4 sqrt(pi)/3)(1 - alpha^2) n sigma^2 chi sqrt(T0/m), with
    /// Carnahan-Starling's chi and 1 - alpha^2 as measured from the collisions (../shared/reference, section 7).
    void reportCooling(Results& results) const {
        const auto& sums = flow_.blocks().blockSums();
        std::vector<double> begin, end, y;
        double from = flow_.startTime();
        for (std::size_t b = 0; b < sums.size(); ++b) {
            const double temperature = flow_.averages(sums[b]).temperature, to = flow_.blockEnds()[b];
            if (temperature > 0) {
                begin.push_back(from - flow_.startTime());
                end.push_back(to - flow_.startTime());
                y.push_back(1 / std::sqrt(temperature));
            }
            from = to;
        }
        if (y.size() < 3) return;
        // A block's mean temperature under Haff's law is T0 / ((1 + t1/t0)(1 + t2/t0)): its 1/sqrt(T) is that
        // of the time sqrt((t0 + t1)(t0 + t2)) - t0, which the fit finds with t0 in two more passes.
        LineFit f;
        double t0 = NAN;
        for (int pass = 0; pass < 3; ++pass) {
            std::vector<double> t;
            for (std::size_t k = 0; k < y.size(); ++k)
                t.push_back(std::isfinite(t0) && t0 > 0 ? std::sqrt((t0 + begin[k]) * (t0 + end[k])) - t0
                                                        : 0.5 * (begin[k] + end[k]));
            f = fitLine(t, y);
            t0 = f.a / f.b;
        }
        const double T0 = 1 / (f.a * f.a);
        const double relVar = f.varA / (f.a * f.a) + f.varB / (f.b * f.b) - 2 * f.covAB / (f.a * f.b);
        results.scalar("Thermo", "haff_time", t0, std::abs(t0) * std::sqrt(std::max(0.0, relVar)));
        results.scalar("Thermo", "haff_initial_temperature", T0, 2 * T0 * std::sqrt(f.varA) / std::abs(f.a));
        const double enskog = enskogHaffTime(T0);
        if (std::isfinite(enskog)) results.scalar("Thermo", "haff_time_enskog", enskog);
        char text[400];
        std::snprintf(text, sizeof text,
                      "the system is cooling (homogeneous cooling, no steady state): the temperature fell by a "
                      "factor %.3g from the first averaging block to the last, so the averages describe no state; "
                      "Haff's law T0/(1 + t/t0)^2 fits with t0 = %.4g%s",
                      y.back() * y.back() / (y.front() * y.front()), t0,
                      std::isfinite(enskog) ? (" (Enskog: " + formatShort(enskog) + ")").c_str() : "");
        results.text("Thermo", "warning", text);
    }

    /// NaN for mixtures (the formula is for one species) and where no collision lost energy.
    double enskogHaffTime(double T0) const {
        const Species& s = sys_.species[sys_.particles.front().species];
        if (sys_.perParticleDiameters()) return NAN;
        for (const auto& p : sys_.particles)
            if (p.species != sys_.particles.front().species) return NAN;
        const double lossFraction = flow_.averages(flow_.blocks().totals()).lossFraction;
        const double n = sys_.numberDensity(), sigma = s.diameter;
        const double phi = M_PI * n * sigma * sigma * sigma / 6;
        const double chi = (1 - phi / 2) / std::pow(1 - phi, 3);
        const double zeta = 4 * std::sqrt(M_PI) / 3 * lossFraction * n * sigma * sigma * chi * std::sqrt(T0 / s.mass);
        return zeta > 0 ? 2 / zeta : NAN;
    }

    static std::string formatShort(double x) {
        char text[32];
        std::snprintf(text, sizeof text, "%.4g", x);
        return text;
    }

    const System& sys_;
    long long block_;
    double tolerance_;
    FlowStatistics flow_;
    StartUp startUp_ = StartUp::Counts;
    /// An energy input below this fraction of what went through the system is round-off.
    static constexpr double kDrivenFraction = 1e-7;
    /// Energies at the start: kinetic (the scale of round-off), and total (with what the interaction stores).
    double kineticStart_ = 0, energyStart_ = 0, startTime_ = 0, lost_ = 0;
    Vec3 momentumStart_ = Vec3::Zero();
};

RICOCHET_REGISTER_PLUGIN(Output, Thermo)

}  // namespace ricochet
