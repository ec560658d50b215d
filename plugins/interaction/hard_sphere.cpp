// Interaction "HardSphere": hard spheres with a constant coefficient of restitution alpha; additive
// diameters sigma_ij = (sigma_i + sigma_j)/2 for mixtures.
//
// Event detection is the numerically stable form of Bannerman et al., Comput. Part. Mech. 1, 191 (2014):
// an overlapping, approaching pair collides now; an overlapping, receding pair has no event; otherwise the
// cancellation-free root. Prediction and execution apply images through Boundary::applyImage, so both see
// the same rounding and cannot disagree about whether a pair approaches.
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"

#include <cmath>

namespace ricochet {

class HardSphere : public Interaction {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Interaction", "HardSphere", "Hard spheres with constant coefficient of restitution.")
                .real("alpha", "1", "", "normal coefficient of restitution (1 = elastic)", 0, 1);
        return schema;
    }

    HardSphere(const Config& config, System& system) : sys_(system), alpha_(config.real("alpha")) {
        const std::size_t n = sys_.species.size();
        sigma2_.resize(n * n);
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b) {
                double s = 0.5 * (sys_.species[a].diameter + sys_.species[b].diameter);
                sigma2_[a * n + b] = s * s;
            }
        monodisperse_ = n == 1;
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override { out.set("alpha", alpha_); }
    double range() const override { return sys_.maxDiameter(); }

    PairEvent predict(std::uint32_t i, const Candidates& c, double now) const override {
        return monodisperse_ ? predictImpl<true>(i, c, now) : predictImpl<false>(i, c, now);
    }

    bool collide(std::uint32_t i, std::uint32_t j, double now, CollisionRecord& rec) override {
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
        rec.impulse = (-mu * (1 + alpha_) * rv / r2) * dr;
        a.v += rec.impulse / mi;
        b.v -= rec.impulse / mj;
        rec.viAfter = a.v;
        rec.vjAfter = b.v;
        rec.normalSpeed2 = rv * rv / r2;
        rec.energyLoss = 0.5 * mu * (1 - alpha_ * alpha_) * rec.normalSpeed2;
        return true;
    }

private:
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

    template <bool Monodisperse>
    PairEvent predictImpl(std::uint32_t i, const Candidates& c, double now) const {
        const Particle* particles = sys_.particles.data();
        const Particle& pi = particles[i];
        const Boundary& box = *sys_.boundary;
        const double offset = box.slidingVelocity() != 0 ? box.offset(now) : 0.0;
        const std::size_t nSpecies = sys_.species.size();
        const double* sigma2Row = sigma2_.data() + (Monodisperse ? 0 : pi.species * nSpecies);
        // Only events up to the horizon are wanted: start from it, with no partner.
        PairEvent best{c.horizon, UINT32_MAX};
        const std::size_t n = c.ids.size();
        const std::uint32_t* ids = c.ids.data();
        const std::uint8_t* images = c.images.data();
        // Scalar form of the Eigen expressions used by collide(), term for term and in the same order
        // ((x + y) + z for dot products; r + v * (now - t) for positions), so both round identically and
        // the components stay in registers.
        const double rx = pi.r.x(), ry = pi.r.y(), rz = pi.r.z();
        const double vx = pi.v.x(), vy = pi.v.y(), vz = pi.v.z();
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t j = ids[k];
            const Particle& pj = particles[j];
            const double tau = now - pj.t;
            double dx = rx - (pj.r.x() + pj.v.x() * tau);
            double dy = ry - (pj.r.y() + pj.v.y() * tau);
            double dz = rz - (pj.r.z() + pj.v.z() * tau);
            double ux = vx - pj.v.x(), uy = vy - pj.v.y(), uz = vz - pj.v.z();
            const std::uint8_t image = images[k];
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

    System& sys_;
    double alpha_;
    std::vector<double> sigma2_;
    bool monodisperse_ = true;
};

RICOCHET_REGISTER_PLUGIN(Interaction, HardSphere)

}  // namespace ricochet
