// Interaction "HardSphere": hard spheres with a constant coefficient of restitution alpha; additive
// diameters sigma_ij = (sigma_i + sigma_j)/2 for mixtures.
//
// Event detection is the numerically stable form of Bannerman et al., Comput. Part. Mech. 1, 191 (2014):
// an overlapping, approaching pair collides now; an overlapping, receding pair has no event; otherwise the
// cancellation-free root. Prediction and execution apply images through Boundary::applyImage, so both see
// the same rounding and cannot disagree about whether a pair approaches.
//
// Inelastic runs (alpha < 1) only, two extras (an elastic run takes neither code path: collide() is
// instantiated twice and alpha == 1 picks the elastic instance, which keeps no per-particle state):
//  - TC model (Luding & McNamara, Granular Matter 1, 113 (1998)): a collision within tc of either partner's
//    previous collision is elastic. tc = 0 (default) is off.
//  - Inelastic-collapse detection: a particle with more than collapse_collisions consecutive collisions, each
//    within collapse_window mean free times of its previous one, is reported (id, partner, position, time)
//    and the run is stopped cleanly after that collision (System::stop, with the diagnosis); `ricochet run`
//    saves the state and exits with status 4. With on_collapse = tc the run goes on instead: the TC model is
//    switched on with tc = tc_fraction mean free times (the collision that found the collapse is complete,
//    so the state is consistent), and the results record when. Collisions the TC model makes elastic do not
//    count. The mean
//    free time is estimated from the state's own clock and collision count, N t / (2 C), or from the Enskog
//    rate at the temperature of the start while C < N.
// Both need each particle's last collision time (local, shifted on rebasing) and its current run of close
// collisions; they are saved as <LastCollisions> rows, so a continued run is exact.
#include "ricochet/errors.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/results.hpp"
#include "ricochet/row_text.hpp"
#include "ricochet/system.hpp"
#include "ricochet/text_util.hpp"
#include "../simd_support.hpp"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace ricochet {

class HardSphere : public Interaction {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Interaction", "HardSphere", "Hard spheres with constant coefficient of restitution.")
                .real("alpha", "1", "", "normal coefficient of restitution (1 = elastic)", 0, 1)
                .real("tc", "0", "time",
                      "TC model (Luding & McNamara 1998): a collision within tc of either partner's previous "
                      "collision is elastic; 0 = off. Inelastic runs only", 0)
                .integer("collapse_collisions", "1000",
                         "inelastic collapse is reported and the run stopped when a particle has more than this "
                         "many consecutive collisions each within collapse_window mean free times of the previous; "
                         "0 = no detection. Inelastic runs only", 0, 1e9)
                .real("collapse_window", "1e-7", "",
                      "time window of collapse detection, as a fraction of the mean free time", 0, 1)
                .text("on_collapse", "stop",
                      "what a detected collapse does: 'stop' the run, or switch on the TC model ('tc') and go on")
                .real("tc_fraction", "1e-4", "",
                      "with on_collapse = tc: tc in mean free times at the collapse", 0, 1)
                .boolean("simd", "true",
                         "predict 8 pairs at a time with AVX-512, or 4 with AVX2, where the processor has it (false: "
                         "one at a time); all give the same bits");
        return schema;
    }

    HardSphere(const Config& config, System& system)
        : sys_(system), alpha_(config.real("alpha")), tc_(config.real("tc")),
          collapseCollisions_(std::uint64_t(config.integer("collapse_collisions"))),
          collapseWindow_(config.real("collapse_window")), onCollapse_(config.text("on_collapse")),
          tcFraction_(config.real("tc_fraction")), simd_(config.boolean("simd")) {
        if (onCollapse_ != "stop" && onCollapse_ != "tc") config.fail("on_collapse", "must be 'stop' or 'tc'");
        if (onCollapse_ == "tc" && !(tcFraction_ > 0)) config.fail("tc_fraction", "must be positive with on_collapse = tc");
        const std::size_t n = sys_.species.size();
        sigma2_.resize(n * n);
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b) {
                double s = 0.5 * (sys_.species[a].diameter + sys_.species[b].diameter);
                sigma2_[a * n + b] = s * s;
            }
        monodisperse_ = n == 1;
        simdLevel_ = simdLevel(simd_);
        elastic_ = alpha_ == 1;
        tracking_ = !elastic_ && (tc_ > 0 || collapseCollisions_ > 0);
        if (tracking_) {
            history_.assign(sys_.size(), History{});
            if (auto rows = config.element().get_child_optional("LastCollisions")) loadHistory(*rows, config.where());
            initialFreeTime_ = enskogFreeTime();
        }
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("alpha", alpha_);
        out.set("tc", tc_);
        out.set("collapse_collisions", (long long)collapseCollisions_);
        out.set("collapse_window", collapseWindow_);
        out.set("on_collapse", onCollapse_);
        out.set("tc_fraction", tcFraction_);
        out.set("simd", simd_);
        if (tracking_ && history_.size() == sys_.size()) addHistoryRows(out.element());
    }
    double range() const override { return sys_.maxDiameter(); }
    void onRebase(double shift) override {
        for (History& h : history_) h.last -= shift;  // -inf (never collided) stays -inf
    }

    PairEvent predict(std::uint32_t i, const Candidates& c, double now) const override {
#ifdef RICOCHET_AVX512
        if (monodisperse_ && simdLevel_ == SimdLevel::Avx512)
            return c.packed ? predictAvx512<true>(i, c, now) : predictAvx512<false>(i, c, now);
        if (monodisperse_ && simdLevel_ == SimdLevel::Avx2)
            return c.packed ? predictAvx2<true>(i, c, now) : predictAvx2<false>(i, c, now);
#endif
        if (c.packed) return monodisperse_ ? predictImpl<true, true>(i, c, now) : predictImpl<false, true>(i, c, now);
        return monodisperse_ ? predictImpl<true, false>(i, c, now) : predictImpl<false, false>(i, c, now);
    }

    bool collide(std::uint32_t i, std::uint32_t j, double now, CollisionRecord& rec) override {
        return elastic_ ? collideImpl<true>(i, j, now, rec) : collideImpl<false>(i, j, now, rec);
    }

private:
    /// Per particle, inelastic runs only: local time of its last collision, and how many consecutive
    /// collisions (ending with that one) came each within the collapse window of the previous.
    struct History {
        double last = -INFINITY;
        std::uint64_t burst = 0;
    };

    template <bool Elastic>
    bool collideImpl(std::uint32_t i, std::uint32_t j, double now, CollisionRecord& rec) {
        Particle& a = sys_.particles[i];
        Particle& b = sys_.particles[j];
        a.streamTo(now);
        b.streamTo(now);
        Vec3 dr = a.r - b.r;
        Vec3 dv = a.v - b.v;
        sys_.boundary->minimumImage(dr, dv, now);
        const double rv = (dr.x() * dv.x() + dr.y() * dv.y()) + dr.z() * dv.z();
        if (!(rv < 0)) return false;  // receding within round-off: no collision
        const double r2 = (dr.x() * dr.x() + dr.y() * dr.y()) + dr.z() * dr.z();
        const double sigma2 = sigma2_[a.species * sys_.species.size() + b.species];
        if (r2 - sigma2 <= 0 && !resolvable(rv, r2, a.v, b.v)) return false;
        const double mi = sys_.species[a.species].mass, mj = sys_.species[b.species].mass;
        const double mu = mi * mj / (mi + mj);
        rec.time = now;
        rec.i = i;
        rec.j = j;
        rec.rij = dr;
        rec.viBefore = a.v;
        rec.vjBefore = b.v;
        double alpha = 1;
        if constexpr (!Elastic) {
            alpha = alpha_;
            if (tracking_) alpha = inelasticBookkeeping(i, j, now);
        }
        rec.impulse = (-mu * (1 + alpha) * rv / r2) * dr;
        a.v += rec.impulse / mi;
        b.v -= rec.impulse / mj;
        rec.viAfter = a.v;
        rec.vjAfter = b.v;
        rec.normalSpeed2 = rv * rv / r2;
        if constexpr (Elastic) rec.energyLoss = 0;
        else rec.energyLoss = 0.5 * mu * (1 - alpha * alpha) * rec.normalSpeed2;
        return true;
    }

    /// TC model and collapse detection for the collision of i and j at `now`; returns the restitution
    /// coefficient to apply.
    double inelasticBookkeeping(std::uint32_t i, std::uint32_t j, double now) {
        if (history_.size() != sys_.size()) history_.resize(sys_.size());  // particles added since construction
        History& hi = history_[i];
        History& hj = history_[j];
        const double gi = now - hi.last, gj = now - hj.last;  // +inf for a first collision
        // 0 <= gap: a state whose clock was reset by an edit may hold "future" times; they do not count.
        const bool soft = tc_ > 0 && ((gi >= 0 && gi < tc_) || (gj >= 0 && gj < tc_));
        // A collision the TC model makes elastic is no evidence of collapse (elastic collisions cannot
        // collapse): it neither extends a run of close collisions nor triggers the report.
        if (collapseCollisions_ > 0 && !soft) {
            const double window = collapseWindow_ * meanFreeTime();
            hi.burst = gi >= 0 && gi < window ? hi.burst + 1 : 0;
            hj.burst = gj >= 0 && gj < window ? hj.burst + 1 : 0;
            if (hi.burst >= collapseCollisions_ || hj.burst >= collapseCollisions_) reportCollapse(hi.burst >= hj.burst ? i : j, hi.burst >= hj.burst ? j : i, now, window);
        }
        hi.last = hj.last = now;
        return soft ? 1.0 : alpha_;
    }

    /// Mean free time (per particle): N t / (2 C) from the state's clock and collision count once every
    /// particle has collided about twice, else the Enskog estimate at the start.
    double meanFreeTime() const {
        const double n = double(sys_.size());
        const double c = double(sys_.collisions);
        const double t = sys_.simTime();
        if (c >= n && t > 0) return n * t / (2 * c);
        return initialFreeTime_;
    }

    /// Enskog mean free time 1 / (4 sqrt(pi) n sigma^2 chi sqrt(T/m)) at the current temperature, with
    /// the Carnahan-Starling chi (capped where the fluid branch ends); +inf for particles at rest.
    double enskogFreeTime() const {
        const double n = double(sys_.size());
        if (n < 1 || !sys_.boundary) return INFINITY;
        double sigma = 0, mass = 0;
        for (const auto& p : sys_.particles) sigma += sys_.species[p.species].diameter, mass += sys_.species[p.species].mass;
        sigma /= n, mass /= n;
        const double density = n / sys_.boundary->volume();
        const double phi = std::min(M_PI * density * sigma * sigma * sigma / 6, 0.55);
        const double chi = (1 - phi / 2) / std::pow(1 - phi, 3);
        const double T = sys_.dynamics ? sys_.kineticTensor(sys_.now).trace() / (3 * n) * 1.0 : 0.0;
        if (!(T > 0)) return INFINITY;
        return 1 / (4 * std::sqrt(M_PI) * density * sigma * sigma * chi * std::sqrt(T / mass));
    }

    void report(Results& results) const override {
        if (!std::isfinite(tcSwitchTime_)) return;
        results.scalar("HardSphere", "tc", tc_);
        results.scalar("HardSphere", "tc_switched_on_time", tcSwitchTime_);
        results.scalar("HardSphere", "tc_switched_on_collision", double(tcSwitchCollision_));
        results.text("HardSphere", "collapse", switchNote_);
    }

    /// on_collapse = tc: the TC model from now on, at tc_fraction of the mean free time.
    void switchOnTc(std::uint32_t i, double now) {
        tc_ = tcFraction_ * meanFreeTime();
        tcSwitchTime_ = sys_.simTime();
        tcSwitchCollision_ = sys_.collisions + 1;
        const Vec3 r = sys_.particles[i].positionAt(now);
        std::ostringstream out;
        out.precision(6);
        out << "inelastic collapse at particle " << i << " (" << r.x() << ", " << r.y() << ", " << r.z() << "), t = "
            << tcSwitchTime_ << ", collision " << tcSwitchCollision_ << ": the TC model was switched on with tc = "
            << tc_ << " (" << tcFraction_ << " mean free times)";
        switchNote_ = out.str();
    }

    void reportCollapse(std::uint32_t i, std::uint32_t j, double now, double window) {
        if (onCollapse_ == "tc" && !(tc_ > 0)) return switchOnTc(i, now);
        const Particle& p = sys_.particles[i];
        const Vec3 r = p.positionAt(now);
        const std::uint64_t burst = history_[i].burst;
        std::ostringstream out;
        out.precision(9);
        out << "inelastic collapse: particle " << i << " (last partner " << j << ") at (" << r.x() << ", " << r.y()
            << ", " << r.z() << "), t = " << sys_.simTime() << ", collision " << sys_.collisions + 1 << ": "
            << burst + 1 << " consecutive collisions each within " << window << " (" << collapseWindow_
            << " mean free times) of the previous one. Remedies: run --on-collapse tc (the TC model from the"
            << " collapse on), Interaction.tc > 0 (e.g. 1e-4 of the mean free time), a larger alpha;"
            << " collapse_collisions = 0 turns detection off";
        sys_.stop.request(out.str());
    }

    void addHistoryRows(ptree& element) const {
        // One row per particle: id, local time of its last collision ("never"), current run of close collisions.
        addRows(element, "LastCollisions", history_.size(), [this](std::size_t i, std::string& text) {
            const History& h = history_[i];
            text += std::to_string(i) + ' ' + (std::isfinite(h.last) ? formatDouble(h.last) : std::string("never")) + ' ' +
                    std::to_string(h.burst) + '\n';
        });
    }

    void loadHistory(const ptree& element, const std::string& where) {
        TextRows rows(element, {"id", "time", "burst"}, where + "<LastCollisions>");
        std::size_t k = 0;
        while (rows.next()) {
            const std::string at = where + "<LastCollisions> row " + std::to_string(k);
            if (k >= history_.size())
                throw InputError(where + "<LastCollisions>: more rows than the " + std::to_string(history_.size()) + " particles");
            if (rows.integer(0) != (long long)k) throw InputError(at + ": id " + std::string(rows.field(0)) + " out of order");
            history_[k].last = rows.field(1) == "never" ? -INFINITY : rows.real(1);
            const long long b = rows.integer(2);
            if (b < 0) throw InputError(at + ": negative burst count");
            history_[k].burst = std::uint64_t(b);
            ++k;
        }
        if (k != history_.size())
            throw InputError(where + "<LastCollisions>: expected " + std::to_string(history_.size()) + " rows (id time burst), read " + std::to_string(k));
    }

    /// At contact, an approach slower than this fraction of the particles' speeds cannot be resolved: the
    /// impulse would be lost to rounding of the velocities, and the pair would "collide" again at once,
    /// for ever (a run whose clock stops while collisions go on). Such a pair is treated as not approaching;
    /// prediction and execution apply the same test to the same numbers, so they never disagree.
    static constexpr double kResolution = 1e-12;
    static bool resolvable(double rv, double r2, const Vec3& vi, const Vec3& vj) {
        const double speed2 = ((vi.x() * vi.x() + vi.y() * vi.y()) + vi.z() * vi.z()) +
                              ((vj.x() * vj.x() + vj.y() * vj.y()) + vj.z() * vj.z());
        return rv * rv > kResolution * kResolution * r2 * speed2;
    }

    template <bool Monodisperse, bool Packed>
    PairEvent predictImpl(std::uint32_t i, const Candidates& c, double now) const {
        const Particle* particles = sys_.particles.data();
        const Particle& pi = particles[i];
        const Boundary& box = *sys_.boundary;
        const double offset = box.slidingVelocity() != 0 ? box.offset(now) : 0.0;
        const std::size_t nSpecies = sys_.species.size();
        const double* sigma2Row = sigma2_.data() + (Monodisperse ? 0 : pi.species * nSpecies);
        // Only events up to the horizon are wanted: start from it, with no partner.
        PairEvent best{c.horizon, UINT32_MAX};
        const std::size_t n = c.size();
        const std::uint32_t* ids = Packed ? c.packed : c.ids.data();
        const std::uint8_t* images = c.images.data();
        // Scalar form of the Eigen expressions used by collide(), term for term and in the same order
        // ((x + y) + z for dot products; r + v * (now - t) for positions), so both round identically and
        // the components stay in registers.
        const double rx = pi.r.x(), ry = pi.r.y(), rz = pi.r.z();
        const double vx = pi.v.x(), vy = pi.v.y(), vz = pi.v.z();
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t j = Packed ? Candidates::idOf(ids[k]) : ids[k];
            const Particle& pj = particles[j];
            const double tau = now - pj.t;
            double dx = rx - (pj.r.x() + pj.v.x() * tau);
            double dy = ry - (pj.r.y() + pj.v.y() * tau);
            double dz = rz - (pj.r.z() + pj.v.z() * tau);
            double ux = vx - pj.v.x(), uy = vy - pj.v.y(), uz = vz - pj.v.z();
            const std::uint8_t image = Packed ? Candidates::imageOf(ids[k]) : images[k];
            if (image != ImageCode::kPrimary) {
                Vec3 dr(dx, dy, dz), dv(ux, uy, uz);
                box.applyImage(dr, dv, ImageCode::nx(image), ImageCode::ny(image), ImageCode::nz(image), offset);
                dx = dr.x(), dy = dr.y(), dz = dr.z();
                ux = dv.x(), uy = dv.y(), uz = dv.z();
            }
            const double rv = (dx * ux + dy * uy) + dz * uz;
            if (!(rv < 0)) continue;  // receding or at rest relative to each other
            const double sigma2 = Monodisperse ? sigma2Row[0] : sigma2Row[pj.species];
            const double r2 = (dx * dx + dy * dy) + dz * dz;
            const double gap = r2 - sigma2;
            double dt = 0;
            if (gap <= 0) {
                if (!resolvable(rv, r2, pi.v, pj.v)) continue;  // see resolvable()
            } else {
                // dt = gap / (-rv + sqrt(disc)) >= gap / (-2 rv): a pair that cannot beat the best so far
                // is dropped before the square root and division (the margin covers their rounding, so the
                // skipped pairs are exactly those whose time would come out later than, or at worst equal
                // to, the best).
                if (gap > -2 * rv * (best.time - now) * (1 + 1e-12)) continue;
                const double v2 = (ux * ux + uy * uy) + uz * uz;
                const double discriminant = rv * rv - v2 * gap;
                if (discriminant < 0) continue;  // they miss
                dt = gap / (-rv + std::sqrt(discriminant));
            }
            const double t = now + dt;
            if (t < best.time || (t == best.time && j < best.partner)) best = {t, j};
        }
        return best.partner == UINT32_MAX ? PairEvent{} : best;
    }

#ifdef RICOCHET_AVX512
    static_assert(offsetof(Particle, r) == 0 && offsetof(Particle, v) == 3 * sizeof(double) &&
                      offsetof(Particle, t) == 6 * sizeof(double) && sizeof(Particle) == 8 * sizeof(double),
                  "predictAvx512 gathers r, v and t as doubles 0-6 of each 64-byte particle record");

    /// predictImpl<true, Packed> for 8 candidates at a time: the same operations in the same order on each lane
    /// (no fused multiply-add: -ffp-contract=off), so every candidate's time has the same bits as on the
    /// scalar path. Both drop a pair whose lower bound already exceeds the best time by a relative 1e-12
    /// before the square root and division (here the best as of the start of the 8; the scalar loop's is
    /// updated pair by pair), which could only matter for two times equal to the last bit with the skipped one
    /// having the lower id: the minimum over (time, id) is otherwise the same.
    template <bool Packed>
    RICOCHET_AVX512_TARGET PairEvent predictAvx512(std::uint32_t i, const Candidates& c, double now) const {
        const Particle* particles = sys_.particles.data();
        const Particle& pi = particles[i];
        const Boundary& box = *sys_.boundary;
        const double* base = reinterpret_cast<const double*>(particles);
        const __m512d offset = _mm512_set1_pd(box.slidingVelocity() != 0 ? box.offset(now) : 0.0);
        const __m512d Lx = _mm512_set1_pd(box.length().x()), Ly = _mm512_set1_pd(box.length().y()),
                      Lz = _mm512_set1_pd(box.length().z()), slide = _mm512_set1_pd(box.slidingVelocity());
        const __m512d rx = _mm512_set1_pd(pi.r.x()), ry = _mm512_set1_pd(pi.r.y()), rz = _mm512_set1_pd(pi.r.z());
        const __m512d vx = _mm512_set1_pd(pi.v.x()), vy = _mm512_set1_pd(pi.v.y()), vz = _mm512_set1_pd(pi.v.z());
        const __m512d vNow = _mm512_set1_pd(now), sigma2 = _mm512_set1_pd(sigma2_[0]), zero = _mm512_setzero_pd();
        const double speedI2 = (pi.v.x() * pi.v.x() + pi.v.y() * pi.v.y()) + pi.v.z() * pi.v.z();
        const __m512d resolution = _mm512_set1_pd(kResolution * kResolution);
        const __m512d minusTwo = _mm512_set1_pd(-2.0), margin = _mm512_set1_pd(1 + 1e-12);
        const __m256i imageMask = _mm256_set1_epi32(int(Candidates::kImageMask));
        const __m256i primary = _mm256_set1_epi32(ImageCode::kPrimary);
        const ImageShifts& shifts = kImageShifts;
        PairEvent best{c.horizon, UINT32_MAX};
        alignas(32) std::uint32_t partners[8];
        const std::uint32_t n = std::uint32_t(c.size());
        for (std::uint32_t k = 0; k < n; k += 8) {
            const std::uint32_t lanes = std::min<std::uint32_t>(8, n - k);
            const __mmask8 live = __mmask8((1u << lanes) - 1);
            __m256i j, image;
            if constexpr (Packed) {
                const __m256i entries = _mm256_maskz_loadu_epi32(live, c.packed + k);
                j = _mm256_srli_epi32(entries, Candidates::kImageBits);
                image = _mm256_and_si256(entries, imageMask);
            } else {
                j = _mm256_maskz_loadu_epi32(live, c.ids.data() + k);
                std::uint64_t codes = 0;  // 8 image bytes, without reading past the end of the vector
                std::memcpy(&codes, c.images.data() + k, lanes);
                image = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(std::int64_t(codes)));
            }
            const __m256i slot = _mm256_slli_epi32(j, 3);  // 8 doubles per particle record
#define RICOCHET_FIELD(f) _mm512_mask_i32gather_pd(zero, live, slot, base + (f), 8)
            const __m512d px = RICOCHET_FIELD(0), py = RICOCHET_FIELD(1), pz = RICOCHET_FIELD(2);
            const __m512d qx = RICOCHET_FIELD(3), qy = RICOCHET_FIELD(4), qz = RICOCHET_FIELD(5);
            const __m512d tau = _mm512_sub_pd(vNow, RICOCHET_FIELD(6));
#undef RICOCHET_FIELD
            __m512d dx = _mm512_sub_pd(rx, _mm512_add_pd(px, _mm512_mul_pd(qx, tau)));
            __m512d dy = _mm512_sub_pd(ry, _mm512_add_pd(py, _mm512_mul_pd(qy, tau)));
            __m512d dz = _mm512_sub_pd(rz, _mm512_add_pd(pz, _mm512_mul_pd(qz, tau)));
            __m512d ux = _mm512_sub_pd(vx, qx), uy = _mm512_sub_pd(vy, qy), uz = _mm512_sub_pd(vz, qz);
            const __mmask8 imaged = _mm256_mask_cmpneq_epi32_mask(live, image, primary);
            if (imaged) {  // as Boundary::applyImage; subtracting +0 leaves the other lanes' bits unchanged
                const __m512d nx = _mm512_mask_i32gather_pd(zero, imaged, image, shifts.nx, 8);
                const __m512d ny = _mm512_mask_i32gather_pd(zero, imaged, image, shifts.ny, 8);
                const __m512d nz = _mm512_mask_i32gather_pd(zero, imaged, image, shifts.nz, 8);
                dx = _mm512_sub_pd(dx, _mm512_mul_pd(ny, offset));
                dy = _mm512_sub_pd(dy, _mm512_mul_pd(ny, Ly));
                ux = _mm512_sub_pd(ux, _mm512_mul_pd(ny, slide));
                dx = _mm512_sub_pd(dx, _mm512_mul_pd(nx, Lx));
                dz = _mm512_sub_pd(dz, _mm512_mul_pd(nz, Lz));
            }
            const __m512d rv = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, ux), _mm512_mul_pd(dy, uy)), _mm512_mul_pd(dz, uz));
            const __mmask8 approaching = _mm512_mask_cmp_pd_mask(live, rv, zero, _CMP_LT_OQ);
            if (!approaching) continue;
            const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
            const __m512d gap = _mm512_sub_pd(r2, sigma2);
            const __mmask8 overlapping = _mm512_mask_cmp_pd_mask(approaching, gap, zero, _CMP_LE_OQ);
            // As the scalar loop: dt >= gap / (-2 rv), so a pair whose bound exceeds the best so far cannot win.
            const __m512d bound = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(minusTwo, rv), _mm512_set1_pd(best.time - now)), margin);
            const __mmask8 apart = approaching & ~overlapping & ~_mm512_cmp_pd_mask(gap, bound, _CMP_GT_OQ);
            if (!(apart | overlapping)) continue;
            const __m512d v2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ux, ux), _mm512_mul_pd(uy, uy)), _mm512_mul_pd(uz, uz));
            const __m512d rvrv = _mm512_mul_pd(rv, rv);
            const __m512d discriminant = _mm512_sub_pd(rvrv, _mm512_mul_pd(v2, gap));
            // scalar: "if (discriminant < 0) continue", so NaN goes on (and loses every comparison below)
            const __mmask8 meeting = apart & ~_mm512_cmp_pd_mask(discriminant, zero, _CMP_LT_OQ);
            const __m512d dt = meeting ? _mm512_maskz_div_pd(meeting, gap, _mm512_add_pd(_mm512_sub_pd(zero, rv), _mm512_maskz_sqrt_pd(meeting, discriminant)))
                                       : zero;
            __mmask8 valid = meeting;
            if (overlapping) {  // see resolvable(): the same products in the same order
                const __m512d speed2 = _mm512_add_pd(
                    _mm512_set1_pd(speedI2),
                    _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(qx, qx), _mm512_mul_pd(qy, qy)), _mm512_mul_pd(qz, qz)));
                const __m512d limit = _mm512_mul_pd(_mm512_mul_pd(resolution, r2), speed2);
                valid |= _mm512_mask_cmp_pd_mask(overlapping, rvrv, limit, _CMP_GT_OQ);
            }
            if (!valid) continue;
            const __m512d t = _mm512_add_pd(vNow, _mm512_mask_blend_pd(overlapping, dt, zero));
            // The earliest of the 8, then the lowest id among the lanes at that time (ties are rare). A NaN time
            // never wins, as on the scalar path.
            valid &= _mm512_cmp_pd_mask(t, t, _CMP_ORD_Q);
            const __m512d masked = _mm512_mask_blend_pd(valid, _mm512_set1_pd(INFINITY), t);
            // (The maskz forms: GCC 12's plain ones warn of an uninitialised operand inside its own header.)
            const __mmask8 all = 0xff;
            const __m512d m4 = _mm512_maskz_min_pd(all, masked, _mm512_maskz_shuffle_f64x2(all, masked, masked, _MM_SHUFFLE(1, 0, 3, 2)));
            const __m512d m2 = _mm512_maskz_min_pd(all, m4, _mm512_maskz_shuffle_f64x2(all, m4, m4, _MM_SHUFFLE(2, 3, 0, 1)));
            const double earliest = _mm512_cvtsd_f64(_mm512_maskz_min_pd(all, m2, _mm512_maskz_permute_pd(all, m2, 0x55)));
            if (!(earliest <= best.time)) continue;
            _mm256_store_si256(reinterpret_cast<__m256i*>(partners), j);
            for (unsigned m = _mm512_mask_cmp_pd_mask(valid, t, _mm512_set1_pd(earliest), _CMP_EQ_OQ); m; m &= m - 1) {
                const std::uint32_t jl = partners[__builtin_ctz(m)];
                if (earliest < best.time || jl < best.partner) best = {earliest, jl};
            }
        }
        return best.partner == UINT32_MAX ? PairEvent{} : best;
    }

    /// predictAvx512 for processors with AVX2 only: 4 candidates at a time, the same operations in the same order.
    /// The 4 records are read as two rows of 4 doubles each (r, v.x; v.y, v.z, t, -) and transposed, which
    /// is cheaper than AVX2's gathers. Lanes past the end repeat the first candidate and are masked off.
    template <bool Packed>
    RICOCHET_AVX2_TARGET PairEvent predictAvx2(std::uint32_t i, const Candidates& c, double now) const {
        const Particle* particles = sys_.particles.data();
        const Particle& pi = particles[i];
        const Boundary& box = *sys_.boundary;
        const double* base = reinterpret_cast<const double*>(particles);
        const __m256d offset = _mm256_set1_pd(box.slidingVelocity() != 0 ? box.offset(now) : 0.0);
        const __m256d Lx = _mm256_set1_pd(box.length().x()), Ly = _mm256_set1_pd(box.length().y()),
                      Lz = _mm256_set1_pd(box.length().z()), slide = _mm256_set1_pd(box.slidingVelocity());
        const __m256d rx = _mm256_set1_pd(pi.r.x()), ry = _mm256_set1_pd(pi.r.y()), rz = _mm256_set1_pd(pi.r.z());
        const __m256d vx = _mm256_set1_pd(pi.v.x()), vy = _mm256_set1_pd(pi.v.y()), vz = _mm256_set1_pd(pi.v.z());
        const __m256d vNow = _mm256_set1_pd(now), sigma2 = _mm256_set1_pd(sigma2_[0]), zero = _mm256_setzero_pd();
        const double speedI2 = (pi.v.x() * pi.v.x() + pi.v.y() * pi.v.y()) + pi.v.z() * pi.v.z();
        const __m256d resolution = _mm256_set1_pd(kResolution * kResolution);
        const __m256d minusTwo = _mm256_set1_pd(-2.0), margin = _mm256_set1_pd(1 + 1e-12);
        const ImageShifts& shifts = kImageShifts;
        PairEvent best{c.horizon, UINT32_MAX};
        const std::uint32_t n = std::uint32_t(c.size());
        for (std::uint32_t k = 0; k < n; k += 4) {
            const std::uint32_t lanes = std::min<std::uint32_t>(4, n - k);
            const unsigned live = (1u << lanes) - 1;
            alignas(16) std::uint32_t j[4];
            alignas(16) std::uint8_t image[4];
            bool imaged = false;
            if constexpr (Packed) {
                imaged = unpackLanes(c.packed + k, lanes, j, image);
            } else {
                for (std::uint32_t l = 0; l < 4; ++l) {
                    const std::uint32_t s = k + (l < lanes ? l : 0);
                    j[l] = c.ids[s];
                    image[l] = c.images[s];
                    imaged |= image[l] != ImageCode::kPrimary;
                }
            }
            const double *a = base + 8 * std::size_t(j[0]), *b = base + 8 * std::size_t(j[1]),
                         *e = base + 8 * std::size_t(j[2]), *f = base + 8 * std::size_t(j[3]);
            // Rows (r.x r.y r.z v.x) and (v.y v.z t -) of the 4 records, transposed into one vector per field.
            const __m256d lo0 = _mm256_unpacklo_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(b));
            const __m256d hi0 = _mm256_unpackhi_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(b));
            const __m256d lo1 = _mm256_unpacklo_pd(_mm256_loadu_pd(e), _mm256_loadu_pd(f));
            const __m256d hi1 = _mm256_unpackhi_pd(_mm256_loadu_pd(e), _mm256_loadu_pd(f));
            const __m256d px = _mm256_permute2f128_pd(lo0, lo1, 0x20), py = _mm256_permute2f128_pd(hi0, hi1, 0x20);
            const __m256d pz = _mm256_permute2f128_pd(lo0, lo1, 0x31), qx = _mm256_permute2f128_pd(hi0, hi1, 0x31);
            const __m256d lo2 = _mm256_unpacklo_pd(_mm256_loadu_pd(a + 4), _mm256_loadu_pd(b + 4));
            const __m256d hi2 = _mm256_unpackhi_pd(_mm256_loadu_pd(a + 4), _mm256_loadu_pd(b + 4));
            const __m256d lo3 = _mm256_unpacklo_pd(_mm256_loadu_pd(e + 4), _mm256_loadu_pd(f + 4));
            const __m256d hi3 = _mm256_unpackhi_pd(_mm256_loadu_pd(e + 4), _mm256_loadu_pd(f + 4));
            const __m256d qy = _mm256_permute2f128_pd(lo2, lo3, 0x20), qz = _mm256_permute2f128_pd(hi2, hi3, 0x20);
            const __m256d tau = _mm256_sub_pd(vNow, _mm256_permute2f128_pd(lo2, lo3, 0x31));
            __m256d dx = _mm256_sub_pd(rx, _mm256_add_pd(px, _mm256_mul_pd(qx, tau)));
            __m256d dy = _mm256_sub_pd(ry, _mm256_add_pd(py, _mm256_mul_pd(qy, tau)));
            __m256d dz = _mm256_sub_pd(rz, _mm256_add_pd(pz, _mm256_mul_pd(qz, tau)));
            __m256d ux = _mm256_sub_pd(vx, qx), uy = _mm256_sub_pd(vy, qy), uz = _mm256_sub_pd(vz, qz);
            if (imaged) {  // as Boundary::applyImage; subtracting +0 leaves the other lanes' bits unchanged
                const __m256d nx = _mm256_setr_pd(shifts.nx[image[0]], shifts.nx[image[1]], shifts.nx[image[2]], shifts.nx[image[3]]);
                const __m256d ny = _mm256_setr_pd(shifts.ny[image[0]], shifts.ny[image[1]], shifts.ny[image[2]], shifts.ny[image[3]]);
                const __m256d nz = _mm256_setr_pd(shifts.nz[image[0]], shifts.nz[image[1]], shifts.nz[image[2]], shifts.nz[image[3]]);
                dx = _mm256_sub_pd(dx, _mm256_mul_pd(ny, offset));
                dy = _mm256_sub_pd(dy, _mm256_mul_pd(ny, Ly));
                ux = _mm256_sub_pd(ux, _mm256_mul_pd(ny, slide));
                dx = _mm256_sub_pd(dx, _mm256_mul_pd(nx, Lx));
                dz = _mm256_sub_pd(dz, _mm256_mul_pd(nz, Lz));
            }
            const __m256d rv = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, ux), _mm256_mul_pd(dy, uy)), _mm256_mul_pd(dz, uz));
            const unsigned approaching = unsigned(_mm256_movemask_pd(_mm256_cmp_pd(rv, zero, _CMP_LT_OQ))) & live;
            // (No early exit when no lane approaches: one unpredictable branch fewer per 4 candidates costs less than
            // the few operations it saved; the test below leaves such groups out all the same.)
            const __m256d r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
            const __m256d gap = _mm256_sub_pd(r2, sigma2);
            const unsigned overlapping = approaching & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(gap, zero, _CMP_LE_OQ)));
            const __m256d bound = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(minusTwo, rv), _mm256_set1_pd(best.time - now)), margin);
            const unsigned apart =
                approaching & ~overlapping & ~unsigned(_mm256_movemask_pd(_mm256_cmp_pd(gap, bound, _CMP_GT_OQ)));
            if (!(apart | overlapping)) continue;
            const __m256d v2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ux, ux), _mm256_mul_pd(uy, uy)), _mm256_mul_pd(uz, uz));
            const __m256d rvrv = _mm256_mul_pd(rv, rv);
            const __m256d discriminant = _mm256_sub_pd(rvrv, _mm256_mul_pd(v2, gap));
            // scalar: "if (discriminant < 0) continue", so NaN goes on (and loses every comparison below)
            const unsigned meeting = apart & ~unsigned(_mm256_movemask_pd(_mm256_cmp_pd(discriminant, zero, _CMP_LT_OQ)));
            __m256d dt = zero;
            if (meeting) {  // lanes not meeting are divided too, harmlessly: their results are never read
                dt = _mm256_div_pd(gap, _mm256_add_pd(_mm256_sub_pd(zero, rv), _mm256_sqrt_pd(discriminant)));
            }
            unsigned valid = meeting;
            if (overlapping) {  // see resolvable(): the same products in the same order
                const __m256d speed2 = _mm256_add_pd(
                    _mm256_set1_pd(speedI2),
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(qx, qx), _mm256_mul_pd(qy, qy)), _mm256_mul_pd(qz, qz)));
                const __m256d limit = _mm256_mul_pd(_mm256_mul_pd(resolution, r2), speed2);
                valid |= overlapping & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(rvrv, limit, _CMP_GT_OQ)));
            }
            if (!valid) continue;
            const __m256d t = _mm256_add_pd(vNow, _mm256_blendv_pd(dt, zero, laneMask(overlapping)));
            // The earliest of the 4, then the lowest id among the lanes at that time. A NaN time never wins.
            valid &= unsigned(_mm256_movemask_pd(_mm256_cmp_pd(t, t, _CMP_ORD_Q)));
            const __m256d masked = _mm256_blendv_pd(_mm256_set1_pd(INFINITY), t, laneMask(valid));
            const __m256d m2 = _mm256_min_pd(masked, _mm256_permute2f128_pd(masked, masked, 0x01));
            const double earliest = _mm256_cvtsd_f64(_mm256_min_pd(m2, _mm256_permute_pd(m2, 0x5)));
            if (!(earliest <= best.time)) continue;
            const unsigned atEarliest = valid & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(t, _mm256_set1_pd(earliest), _CMP_EQ_OQ)));
            for (unsigned m = atEarliest; m; m &= m - 1) {
                const std::uint32_t jl = j[__builtin_ctz(m)];
                if (earliest < best.time || jl < best.partner) best = {earliest, jl};
            }
        }
        return best.partner == UINT32_MAX ? PairEvent{} : best;
    }

    /// The ids and image codes of up to 4 packed candidates at `entries`, lanes past `lanes` repeating the
    /// first; true if any is not the primary image. A masked load reads nothing past the list's end. One
    /// vector step instead of a scalar loop of ~50 instructions per group of 4 (callgrind).
    static RICOCHET_AVX2_TARGET bool unpackLanes(const std::uint32_t* entries, std::uint32_t lanes, std::uint32_t* j,
                                                 std::uint8_t* image) {
        alignas(16) static constexpr std::int32_t tails[5][4] = {
            {0, 0, 0, 0}, {-1, 0, 0, 0}, {-1, -1, 0, 0}, {-1, -1, -1, 0}, {-1, -1, -1, -1}};
        const __m128i live = _mm_load_si128(reinterpret_cast<const __m128i*>(tails[lanes]));
        __m128i raw = _mm_maskload_epi32(reinterpret_cast<const int*>(entries), live);
        raw = _mm_blendv_epi8(_mm_shuffle_epi32(raw, 0), raw, live);
        const __m128i codes = _mm_and_si128(raw, _mm_set1_epi32(int(Candidates::kImageMask)));
        _mm_store_si128(reinterpret_cast<__m128i*>(j), _mm_srli_epi32(raw, Candidates::kImageBits));
        const __m128i bytes = _mm_shuffle_epi8(codes, _mm_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1));
        const int four = _mm_cvtsi128_si32(bytes);
        std::memcpy(image, &four, 4);
        const __m128i primary = _mm_cmpeq_epi32(codes, _mm_set1_epi32(ImageCode::kPrimary));
        return _mm_movemask_ps(_mm_castsi128_ps(primary)) != 0xF;
    }

    /// Lanes of a 4-bit mask as all-ones doubles, for blends.
    static RICOCHET_AVX2_TARGET __m256d laneMask(unsigned bits) {
        alignas(32) static constexpr std::int64_t table[16][4] = {
            {0, 0, 0, 0},   {-1, 0, 0, 0},   {0, -1, 0, 0},   {-1, -1, 0, 0},   {0, 0, -1, 0},   {-1, 0, -1, 0},
            {0, -1, -1, 0}, {-1, -1, -1, 0}, {0, 0, 0, -1},   {-1, 0, 0, -1},   {0, -1, 0, -1},  {-1, -1, 0, -1},
            {0, 0, -1, -1}, {-1, 0, -1, -1}, {0, -1, -1, -1}, {-1, -1, -1, -1}};
        return _mm256_load_pd(reinterpret_cast<const double*>(table[bits & 15]));
    }

#endif

    System& sys_;
    double alpha_;
    double tc_;
    std::uint64_t collapseCollisions_;
    double collapseWindow_;
    std::string onCollapse_;
    double tcFraction_;
    double tcSwitchTime_ = NAN;  ///< simulated time at which this run switched the TC model on, if it did
    std::uint64_t tcSwitchCollision_ = 0;
    std::string switchNote_;
    std::vector<double> sigma2_;
    bool simd_;
    SimdLevel simdLevel_ = SimdLevel::Scalar;  ///< monodisperse predictions through predictAvx512 or predictAvx2
    bool monodisperse_ = true;
    bool elastic_ = true;
    bool tracking_ = false;  ///< inelastic, with TC or collapse detection: history_ is kept
    std::vector<History> history_;
    double initialFreeTime_ = INFINITY;
};

RICOCHET_REGISTER_PLUGIN(Interaction, HardSphere)

}  // namespace ricochet
