// Interaction "RoughHardSphere" and output "Rotation": hard spheres with rotational degrees of freedom.
//
// The collision rule is the standard one of rough granular spheres (Huthmann & Zippelius, Phys. Rev. E 56,
// R6275 (1997); Luding, Huthmann, McNamara & Zippelius, Phys. Rev. E 58, 3416 (1998)). With n the unit
// vector from j to i at contact, a = sigma/2 the radii and w the angular velocities, the velocity of the
// contact points relative to each other is g = v_i - v_j - (a_i w_i + a_j w_j) x n. Its normal part is
// reversed with restitution alpha and its tangential part with beta in [-1, 1]:
//     n.g' = -alpha n.g,    g_t' = -beta g_t    (beta = -1: smooth, beta = 1: perfectly rough).
// The moment of inertia is I = kappa m sigma^2 / 4 (kappa = 2/5 for a uniform sphere). The impulse on i is
// J = -mu (1 + alpha)(n.g) n - mu_t (1 + beta) g_t with mu the reduced mass and mu_t = mu kappa / (1 + kappa)
// (1/mu_t = 1/mu + a_i^2/I_i + a_j^2/I_j); w_i changes by -(a_i/I_i) n x J, w_j by -(a_j/I_j) n x J. The
// energy lost in one collision is exactly
//     Delta E = (mu/2)(1 - alpha^2)(n.g)^2 + (mu_t/2)(1 - beta^2)|g_t|^2,
// which the record carries (energyLoss: what is lost, not what moved into rotation).
//
// Rotation does not bend trajectories: contacts are predicted exactly as for smooth spheres, by the same
// arithmetic as HardSphere (its vector kernels for one species, its scalar loop otherwise), so beta = -1
// gives HardSphere's trajectories bit for bit. The angular velocities are the plugin's own state, saved as
// <AngularVelocities> rows (id wx wy wz) for an exact continuation; a scene that does not name the plugin
// carries none.
//
// Dissipative runs (alpha < 1, or beta neither -1 nor 1) have HardSphere's TC model and inelastic-collapse
// detection (collision_history.hpp). A collision the TC model softens is elastic and smooth (alpha = 1,
// beta = -1): no energy is lost and the spins are left as they are, so the rapid collisions of a cluster
// neither dissipate nor trade energy between translation and rotation (a perfectly rough elastic rule,
// beta = 1, would keep the energy but still drive the spins by collisions the model deems unphysical);
// at beta = -1 it is HardSphere's TC model bit for bit.
//
// The output "Rotation" averages the rotational temperature T_rot = sum I |w - W|^2 / (3 N) (W = -(shear
// rate / 2) z, the spin of the imposed flow) over time with the translational one, and compares their ratio
// with the homogeneous-cooling prediction (see homogeneousCooling() below), or, sheared or driven by a
// thermostat's kicks, with the torque-free steady ratio (torqueFreeRatio()). The ratio's block series is judged
// for stationarity as Thermo and Shear judge theirs (stationarity.hpp): in homogeneous cooling the ratio is
// steady while both temperatures decay, so the ratio, not T, is what is judged, and a cooling T is said so.
#include "ricochet/block_average.hpp"
#include "ricochet/errors.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"
#include "ricochet/row_text.hpp"
#include "ricochet/stationarity.hpp"
#include "ricochet/system.hpp"
#include "ricochet/text_util.hpp"
#include "../simd_support.hpp"
#include "collision_history.hpp"
#include "hard_sphere_kernels.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace ricochet {

namespace rough {

/// The constants of the homogeneous cooling state of rough spheres in three dimensions, from the Enskog
/// collision averages over Maxwellian translational and rotational velocities (Huthmann & Zippelius 1997;
/// Luding et al. 1998, eqs. 10-13; derived again in doc/scenes.md, "Rough spheres"):
///     dT_tr/dt = (4 nu / 3)(-A T_tr + B T_rot),   dT_rot/dt = (4 nu / 3)(B T_tr - C T_rot),
/// eta = kappa (1 + beta) / (2 (1 + kappa)), A = (1 - alpha^2)/4 + eta (1 - eta), B = eta^2 / kappa,
/// C = (eta / kappa)(1 - eta / kappa), nu = 4 sqrt(pi) n sigma^2 chi sqrt(T_tr / m) the collision frequency.
/// The ratio R = T_rot / T_tr settles where both cool at the same rate: B R^2 + (C - A) R - B = 0, and then
/// T_tr follows Haff's law T0 / (1 + t/t0)^2 with t0 = 2 / [(4 nu(T0) / 3)(A - B R)].
struct HomogeneousCooling {
    double A = 0, B = 0, C = 0, ratio = 0;
    /// (4/3)(A - B R): the cooling rate of T_tr in units of the collision frequency.
    double rate = 0;
};

inline HomogeneousCooling homogeneousCooling(double alpha, double beta, double kappa) {
    HomogeneousCooling h;
    const double eta = kappa * (1 + beta) / (2 * (1 + kappa));
    h.A = (1 - alpha * alpha) / 4 + eta * (1 - eta);
    h.B = eta * eta / kappa;
    h.C = eta / kappa * (1 - eta / kappa);
    if (h.B > 0) {
        const double d = (h.A - h.C) / (2 * h.B);
        h.ratio = d + std::sqrt(d * d + 1);
    }
    h.rate = 4.0 / 3.0 * (h.A - h.B * h.ratio);
    return h;
}

/// T_rot / T_tr in a steady state whose energy source acts on translation only (shear, a thermostat's kicks):
/// no torque feeds the spins, so dT_rot/dt = 0 alone fixes R = B / C = kappa (1 + beta) / (1 + 2 kappa - beta),
/// whatever alpha and the density (the same closure as homogeneousCooling()).
inline double torqueFreeRatio(double beta, double kappa) { return kappa * (1 + beta) / (1 + 2 * kappa - beta); }

}  // namespace rough

class RoughHardSphere : public Interaction {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            CollisionHistory::addParameters(
                PluginSchema("Interaction", "RoughHardSphere",
                             "Rough hard spheres: normal restitution alpha, tangential restitution beta, rotation.")
                    .real("alpha", "1", "", "normal coefficient of restitution (1 = elastic)", 0, 1)
                    .real("beta", "-1", "",
                          "tangential coefficient of restitution: -1 smooth (as HardSphere), 0 sticking, 1 perfectly "
                          "rough",
                          -1, 1)
                    .real("kappa", "0.4", "", "moment of inertia I = kappa m sigma^2 / 4 (2/5: uniform sphere)", 1e-6,
                          1)
                    .real("rotational_temperature", "0", "",
                          "a state without <AngularVelocities> draws them from a Maxwellian at this temperature (0: "
                          "at rest)",
                          0))
                .boolean("simd", "true", "predict with HardSphere's vector kernels where the processor has them");
        return schema;
    }

    RoughHardSphere(const Config& config, System& system)
        : sys_(system),
          alpha_(config.real("alpha")),
          beta_(config.real("beta")),
          kappa_(config.real("kappa")),
          initialRotation_(config.real("rotational_temperature")),
          simd_(config.boolean("simd")),
          history_(config, system, "RoughHardSphere", "a larger alpha, beta nearer -1 or 1") {
        const std::size_t n = sys_.species.size();
        sigma2_ = hard_sphere::contactTable(sys_);
        monodisperse_ = n == 1;
        simdLevel_ = simdLevel(simd_);
        smooth_ = beta_ == -1;
        omega_.assign(sys_.size(), Vec3::Zero());
        if (auto rows = config.element().get_child_optional("AngularVelocities"))
            loadAngularVelocities(*rows, config.where());
        else if (initialRotation_ > 0) drawAngularVelocities();
        tracking_ = dissipative() && history_.wanted();
        if (tracking_) history_.start(config);
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("alpha", alpha_)
            .set("beta", beta_)
            .set("kappa", kappa_)
            .set("rotational_temperature", initialRotation_);
        history_.saveParameters(out);
        out.set("simd", simd_);
        if (tracking_) history_.saveRows(out.element());
        addRows(out.element(), "AngularVelocities", omega_.size(), [this](std::size_t i, std::string& text) {
            const Vec3& w = omega_[i];
            text += std::to_string(i) + ' ' + formatDouble(w.x()) + ' ' + formatDouble(w.y()) + ' ' +
                    formatDouble(w.z()) + '\n';
        });
    }
    double range() const override { return sys_.maxDiameter(); }
    void onRebase(double shift) override { history_.rebase(shift); }
    void report(Results& results) const override { history_.report(results); }

    double alpha() const { return alpha_; }
    double beta() const { return beta_; }
    double kappa() const { return kappa_; }
    double inertia(std::uint32_t i) const {
        const double d = sys_.diameter(i);
        return kappa_ * sys_.mass(i) * d * d / 4;
    }
    const Vec3& angularVelocity(std::uint32_t i) const { return omega_[i]; }
    /// The spin of the imposed flow (flow x, gradient y): rotational temperatures are taken relative to it.
    Vec3 flowSpin() const { return Vec3(0, 0, sys_.dynamics ? -0.5 * sys_.dynamics->shearRate() : 0.0); }
    /// sum (I/2)|w - W|^2, from the angular velocities (O(N)).
    double rotationalEnergy() const {
        const Vec3 spin = flowSpin();
        double e = 0;
        for (std::uint32_t i = 0; i < omega_.size(); ++i) e += 0.5 * inertia(i) * (omega_[i] - spin).squaredNorm();
        return e;
    }
    /// The change of rotationalEnergy() in the last collision (read by Rotation's onCollision).
    double lastRotationalChange() const { return lastRotationalChange_; }
    double storedEnergy() const override { return rotationalEnergy(); }

    PairEvent predict(std::uint32_t i, const Candidates& c, double now) const override {
#ifdef RICOCHET_AVX512
        if (monodisperse_ && simdLevel_ != SimdLevel::Scalar)
            return hard_sphere::predictWithKernel(simdLevel_, sys_, i, c, now, sigma2_[0]);
#endif
        // HardSphere's scalar loop for a mixture, so that beta = -1 gives its bits.
        return c.packed ? hard_sphere::predictScalar<false, true>(sys_, sigma2_.data(), i, c, now)
                        : hard_sphere::predictScalar<false, false>(sys_, sigma2_.data(), i, c, now);
    }

    bool collide(std::uint32_t i, std::uint32_t j, double now, CollisionRecord& rec) override {
        if (omega_.size() != sys_.size()) omega_.resize(sys_.size(), Vec3::Zero());  // particles added since
        Particle& a = sys_.particles[i];
        Particle& b = sys_.particles[j];
        a.streamTo(now);
        b.streamTo(now);
        auto sigma2 = [&] { return sigma2_[a.species * sys_.species.size() + b.species]; };
        hard_sphere::Contact c;
        if (!hard_sphere::meet(sys_, i, j, now, sigma2, c, rec)) return false;
        const double rv = c.rv, r2 = c.r2, mu = c.mu, mi = c.mi, mj = c.mj;
        const bool soft = tracking_ && history_.record(i, j, now);  // the TC model: elastic and smooth
        const double alpha = soft ? 1.0 : alpha_;
        // The normal impulse exactly as HardSphere computes it, so that beta = -1 is HardSphere bit for bit.
        rec.impulse = (-mu * (1 + alpha) * rv / r2) * c.dr;
        rec.normalSpeed2 = rv * rv / r2;
        rec.energyLoss = alpha == 1 ? 0.0 : 0.5 * mu * (1 - alpha * alpha) * rec.normalSpeed2;
        lastRotationalChange_ = 0;
        if (!smooth_ && !soft) addTangentialImpulse(i, j, c.dr, c.dv, mu, rec);
        a.v += rec.impulse / mi;
        b.v -= rec.impulse / mj;
        rec.viAfter = a.v;
        rec.vjAfter = b.v;
        return true;
    }

private:
    /// Collisions lose energy: inelastic (alpha < 1) or frictional (beta neither -1 nor 1).
    bool dissipative() const { return alpha_ < 1 || (beta_ != -1 && beta_ != 1); }

    /// The tangential part of the impulse, and the spins it changes (see the top of the file).
    void addTangentialImpulse(std::uint32_t i, std::uint32_t j, const Vec3& dr, const Vec3& dv, double mu,
                              CollisionRecord& rec) {
        const Vec3 n = dr.normalized();
        const double ai = 0.5 * sys_.diameter(i), aj = 0.5 * sys_.diameter(j);
        Vec3& wi = omega_[i];
        Vec3& wj = omega_[j];
        const Vec3 g = dv - (ai * wi + aj * wj).cross(n);
        const Vec3 gt = g - g.dot(n) * n;
        const double muT = mu * kappa_ / (1 + kappa_);
        const Vec3 jt = -muT * (1 + beta_) * gt;
        rec.impulse += jt;
        rec.energyLoss += 0.5 * muT * (1 - beta_ * beta_) * gt.squaredNorm();
        const Vec3 spin = flowSpin();
        const double Ii = inertia(i), Ij = inertia(j);
        const double before = 0.5 * Ii * (wi - spin).squaredNorm() + 0.5 * Ij * (wj - spin).squaredNorm();
        const Vec3 torque = n.cross(jt);
        wi -= (ai / Ii) * torque;
        wj -= (aj / Ij) * torque;
        lastRotationalChange_ = 0.5 * Ii * (wi - spin).squaredNorm() + 0.5 * Ij * (wj - spin).squaredNorm() - before;
    }

    void drawAngularVelocities() {
        std::normal_distribution<double> gauss(0.0, 1.0);
        for (std::uint32_t i = 0; i < omega_.size(); ++i) {
            const double s = std::sqrt(initialRotation_ / inertia(i));
            for (int a = 0; a < 3; ++a) omega_[i][a] = s * gauss(sys_.rng);
        }
    }

    void loadAngularVelocities(const ptree& element, const std::string& where) {
        const std::string at = where + "<AngularVelocities>";
        TextRows rows(element, {"id", "wx", "wy", "wz"}, at);
        std::size_t k = 0;
        while (rows.next()) {
            if (k >= omega_.size())
                throw InputError(at + ": more rows than the " + std::to_string(omega_.size()) + " particles");
            if (rows.integer(0) != (long long)k)
                throw InputError(at + " row " + std::to_string(k) + ": id " + std::string(rows.field(0)) +
                                 " out of order");
            omega_[k] = Vec3(rows.real(1), rows.real(2), rows.real(3));
            ++k;
        }
        if (k != omega_.size())
            throw InputError(at + ": expected " + std::to_string(omega_.size()) + " rows (id wx wy wz), read " +
                             std::to_string(k));
    }

    static bool resolvable(double rv, double r2, const Vec3& vi, const Vec3& vj) {
        return hard_sphere::resolvable(rv, r2, vi, vj);
    }

    System& sys_;
    double alpha_, beta_, kappa_, initialRotation_;
    bool simd_;
    SimdLevel simdLevel_ = SimdLevel::Scalar;
    bool monodisperse_ = true;
    bool smooth_ = true;
    std::vector<double> sigma2_;
    std::vector<Vec3> omega_;
    double lastRotationalChange_ = 0;
    CollisionHistory history_;  ///< TC model and collapse detection, kept while tracking_
    bool tracking_ = false;     ///< dissipative, with TC or collapse detection
};

RICOCHET_REGISTER_PLUGIN(Interaction, RoughHardSphere)

// ---------------------------------------------------------------------------------------------------------
/// Output "Rotation": the time averages of the translational and rotational temperatures and of their ratio,
/// with block errors, against the homogeneous-cooling constant.
class Rotation : public Output {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Output", "Rotation",
                         "Rough spheres: rotational and translational temperatures, their ratio against theory.")
                .integer("block_collisions", "0", "collisions per averaging block (0: 5 per particle)", 0)
                .real("steady_tolerance", "0.02", "",
                      "largest relative change of the temperature ratio (between the averaged window's halves, or "
                      "of a start-up against the rest) still called steady whatever its significance",
                      0);
        return schema;
    }

    Rotation(const Config& config, const System& system)
        : sys_(system), block_(config.integer("block_collisions")), tolerance_(config.real("steady_tolerance")) {
        if (!dynamic_cast<const RoughHardSphere*>(system.interaction.get()))
            throw InputError(config.where() + ": the Rotation output needs Interaction RoughHardSphere, not " +
                             (system.interaction ? system.interaction->type() : std::string("none")));
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("block_collisions", block_).set("steady_tolerance", tolerance_);
    }
    unsigned hooks() const override { return Collisions | Kicks; }

    void onRunStart(double now, const RunInfo& info) override {
        rough_ = dynamic_cast<const RoughHardSphere*>(sys_.interaction.get());
        if (!rough_) throw RunError("the Rotation output needs Interaction RoughHardSphere");
        blockSize_ = block_ > 0 ? std::uint64_t(block_) : 5 * sys_.size();
        stats_.resize(kSums);
        startUp_ = info.startUp;
        kicked_ = false;
        blockEnds_.clear();
        startTime_ = sys_.timeOrigin + now;
        start(now);
    }
    /// Statistics start afresh (after `run --equilibrate`); the kinetic tensor and the spins go on.
    void onReset() override {
        advanceTo(sys_.now);
        stats_.clear();
        blockEnds_.clear();
        startTime_ = sys_.timeOrigin + sys_.now;
        inBlock_ = 0;
        startTemperature_ = K_.trace() / (3.0 * double(sys_.size()));
    }
    void onRebase(double shift) override { last_ -= shift; }

    void onCollision(const CollisionRecord& c) override {
        advanceTo(c.time);
        const Dynamics& dyn = *sys_.dynamics;
        const Particle& pi = sys_.particles[c.i];
        const Particle& pj = sys_.particles[c.j];
        addKinetic(sys_.mass(c.i), dyn.peculiar(c.viBefore, pi.r), dyn.peculiar(c.viAfter, pi.r));
        addKinetic(sys_.mass(c.j), dyn.peculiar(c.vjBefore, pj.r), dyn.peculiar(c.vjAfter, pj.r));
        rotational_ += rough_->lastRotationalChange();
        stats_[kCollisions] += 1;
        if (++inBlock_ >= blockSize_) closeBlock(c.time);
    }
    void onKick(const KickRecord& k) override {
        kicked_ = true;
        advanceTo(k.time);
        const Particle& p = sys_.particles[k.i];
        addKinetic(sys_.mass(k.i), sys_.dynamics->peculiar(k.vBefore, p.r), sys_.dynamics->peculiar(k.vAfter, p.r));
    }

    void onRunEnd(double now, Results& results) override {
        advanceTo(now);
        const double n3 = 3.0 * double(sys_.size());
        auto derive = [n3](const std::vector<double>& s) {
            const double t = s[kDuration];
            const double tTr = s[kKinetic] / (t * n3), tRot = 2 * s[kRotational] / (t * n3);
            return std::vector<double>{tTr, tRot, tRot / tTr};
        };
        const Window w = window(derive);
        const auto e = stats_.estimate(derive, w.firstBlock);
        const char* section = "Rotation";
        results.scalar(section, "translational_temperature", e.value[0], e.error[0]);
        results.scalar(section, "rotational_temperature", e.value[1], e.error[1]);
        results.scalar(section, "temperature_ratio", e.value[2], e.error[2]);
        results.markHeadline(section, "rotational_temperature");
        results.markHeadline(section, "temperature_ratio");
        results.scalar(section, "final_rotational_temperature", 2 * rough_->rotationalEnergy() / n3);
        results.scalar(section, "blocks", double(stats_.blocks() - w.firstBlock));
        reportWindow(results, w);
        const auto h = rough::homogeneousCooling(rough_->alpha(), rough_->beta(), rough_->kappa());
        const bool driven = sys_.dynamics->shearRate() != 0 || kicked_;
        results.scalar(section, "temperature_ratio_theory",
                       driven ? rough::torqueFreeRatio(rough_->beta(), rough_->kappa()) : h.ratio);
        if (!driven) {
            const double t0 = haffTime(h);
            if (std::isfinite(t0)) results.scalar(section, "haff_time_theory", t0);
        }
    }

private:
    enum Sum : std::size_t { kDuration = 0, kKinetic = 1, kRotational = 2, kCollisions = 3, kSums = 4 };
    /// The averaged blocks and the judgement of the ratio's series (and of T_tr's, to say that it cools).
    struct Window {
        Stationarity ratio, translational;
        std::size_t firstBlock = 0;
        bool steady = false;
        std::string reason;
    };

    template <class Derive>
    Window window(const Derive& derive) const {
        std::vector<double> ratio, translational;
        for (const auto& block : stats_.blockSums()) {
            const auto values = derive(block);
            translational.push_back(values[0]);
            ratio.push_back(values[2]);
        }
        StationarityOptions options;
        options.tolerance = tolerance_;
        const JointStationarity joint = judgeStationarity(std::vector<std::vector<double>>{ratio}, options);
        Window w;
        w.ratio = joint.each.front();
        w.firstBlock = startUp_ == StartUp::Discarded ? joint.start : 0;
        const bool transientCounts = startUp_ == StartUp::Counts;
        w.steady = joint.steady(transientCounts);
        w.reason = joint.reason({"temperature ratio"}, transientCounts);
        // T_tr judged from the same first block: a drift downwards there is cooling.
        const std::vector<double> tail(
            translational.begin() + std::ptrdiff_t(std::min(w.firstBlock, translational.size())), translational.end());
        w.translational = judgeStationarity(tail, options);
        return w;
    }

    /// T_tr of the first averaged block over that of the last.
    double firstOverLast(std::size_t firstBlock) const {
        const auto& blocks = stats_.blockSums();
        if (blocks.size() <= firstBlock) return NAN;
        auto temperature = [](const std::vector<double>& s) { return s[kKinetic] / s[kDuration]; };
        return temperature(blocks[firstBlock]) / temperature(blocks.back());
    }

    /// Whether the ratio is steady and over which blocks, and whether the temperatures cool meanwhile.
    void reportWindow(Results& results, const Window& w) const {
        const char* section = "Rotation";
        results.scalar(section, "ratio_steady_state", w.steady ? 1 : 0);
        results.markHeadline(section, "ratio_steady_state");
        results.scalar(section, "ratio_window_start_time",
                       w.firstBlock > 0 ? blockEnds_[w.firstBlock - 1] : startTime_);
        double transient = 0;
        for (std::size_t b = 0; b < w.ratio.start; ++b) transient += stats_.blockSums()[b][kCollisions];
        results.scalar(section, "ratio_transient_collisions", transient);
        // Without shear: T_tr falls over the window or from a start-up into it (Thermo's rule).
        const bool cooling = sys_.dynamics->shearRate() == 0 && w.translational.falls();
        results.scalar(section, "temperatures_cooling", cooling ? 1 : 0);
        if (!w.steady) results.text(section, "warning", "temperature ratio: no steady state: " + w.reason);
        else if (cooling) {
            char text[300];
            std::snprintf(text, sizeof text,
                          "the temperature ratio is steady while the temperatures cool (homogeneous cooling): T_tr "
                          "fell by a factor %.3g from the first averaging block to the last, so the temperatures are "
                          "averages over the decay and describe no state; the ratio does",
                          firstOverLast(w.firstBlock));
            results.text(section, "note", text);
        }
    }

    void start(double now) {
        last_ = now;
        inBlock_ = 0;
        K_ = sys_.kineticTensor(now);
        rotational_ = rough_->rotationalEnergy();
        startTemperature_ = K_.trace() / (3.0 * double(sys_.size()));
    }

    void advanceTo(double t) {
        const double tau = t - last_;
        if (tau <= 0) return;
        Mat3 integral = Mat3::Zero();
        sys_.dynamics->advanceKinetic(K_, tau, integral);
        stats_[kDuration] += tau;
        stats_[kKinetic] += integral.trace();
        stats_[kRotational] += rotational_ * tau;
        last_ = t;
    }

    void addKinetic(double m, const Vec3& before, const Vec3& after) {
        K_ += m * (after * after.transpose() - before * before.transpose());
    }

    /// Recomputed from the particles once per block, so round-off cannot accumulate.
    void closeBlock(double t) {
        stats_.closeBlock();
        blockEnds_.push_back(sys_.timeOrigin + t);
        inBlock_ = 0;
        K_ = sys_.kineticTensor(t);
        rotational_ = rough_->rotationalEnergy();
    }

    /// Haff time of T_tr in the homogeneous cooling state, from the translational temperature where the
    /// averages start: t0 = 2 / (rate nu(T0)), nu the Enskog collision frequency with Carnahan-Starling's chi.
    /// NaN for mixtures.
    double haffTime(const rough::HomogeneousCooling& h) const {
        for (const auto& p : sys_.particles)
            if (p.species != sys_.particles.front().species) return NAN;
        const Species& s = sys_.species[sys_.particles.front().species];
        const double n = sys_.numberDensity(), sigma = s.diameter;
        const double phi = M_PI * n * sigma * sigma * sigma / 6;
        const double chi = (1 - phi / 2) / std::pow(1 - phi, 3);
        const double nu = 4 * std::sqrt(M_PI) * n * sigma * sigma * chi * std::sqrt(startTemperature_ / s.mass);
        const double zeta = h.rate * nu;
        return zeta > 0 ? 2 / zeta : NAN;
    }

    const System& sys_;
    long long block_;
    double tolerance_;
    StartUp startUp_ = StartUp::Counts;
    bool kicked_ = false;            // a system event set a velocity in this run: a driven, not a cooling, state
    double startTime_ = 0;           ///< simulated time where the averages start
    std::vector<double> blockEnds_;  ///< simulated time at the end of each closed block
    const RoughHardSphere* rough_ = nullptr;
    std::uint64_t blockSize_ = 1, inBlock_ = 0;
    BlockAverage stats_;
    Mat3 K_ = Mat3::Zero();
    double rotational_ = 0, last_ = 0, startTemperature_ = NAN;
};

RICOCHET_REGISTER_PLUGIN(Output, Rotation)

}  // namespace ricochet
