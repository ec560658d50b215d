// Dynamics "SLLOD": homogeneous simple shear, u = gamma_dot (y - L_y/2) x. Without forces between events
// the lab velocity is constant (straight flights), while the peculiar velocity drifts,
// V_x(t) = V_x(0) - gamma_dot V_y t. The strain rate is the boundary's (LeesEdwards), so it is stated once.
#include "ricochet/errors.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"

#include <cmath>

namespace ricochet {

class Sllod : public Dynamics {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema("Dynamics", "SLLOD",
                                         "Simple shear with the boundary's strain rate; statistics from peculiar velocities.");
        return schema;
    }
    Sllod(const Config& config, System& system) : sys_(system) {
        if (!sys_.boundary || sys_.boundary->slidingVelocity() == 0)
            throw InputError(config.where() + ": SLLOD needs a sliding boundary (LeesEdwards with shear_rate > 0)");
    }
    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter&) const override {}

    double shearRate() const override { return sys_.boundary->slidingVelocity() / sys_.boundary->length().y(); }

    Vec3 peculiar(const Vec3& v, const Vec3& r) const override {
        Vec3 V = v;
        V.x() -= shearRate() * (r.y() - 0.5 * sys_.boundary->length().y());
        return V;
    }

    void advanceKinetic(Mat3& K, double tau, Mat3& integral) const override {
        // sum m V V with V_x(t) = V_x - g V_y t: closed form in the totals, so O(1) per event.
        const double g = shearRate(), t2 = tau * tau, t3 = t2 * tau;
        Mat3 I = K * tau;
        I(0, 0) += -g * K(0, 1) * t2 + g * g * K(1, 1) * t3 / 3;
        I(0, 1) += -g * K(1, 1) * t2 / 2;
        I(0, 2) += -g * K(1, 2) * t2 / 2;
        I(1, 0) = I(0, 1);
        I(2, 0) = I(0, 2);
        integral += I;
        K(0, 0) += -2 * g * K(0, 1) * tau + g * g * K(1, 1) * t2;
        K(0, 1) -= g * K(1, 1) * tau;
        K(0, 2) -= g * K(1, 2) * tau;
        K(1, 0) = K(0, 1);
        K(2, 0) = K(0, 2);
    }

    double flightLength(const Vec3& V, double tau) const override {
        // |V(s)| over the flight, s = time before its end: V_x = a + b s, the other components constant c.
        const double a = V.x(), b = shearRate() * V.y(), c2 = V.y() * V.y() + V.z() * V.z();
        if (std::abs(b * tau) < 1e-6 * (std::abs(a) + std::sqrt(c2)) || c2 == 0) {
            const double mid = a + 0.5 * b * tau;
            return std::sqrt(mid * mid + c2) * tau;
        }
        auto F = [c2](double u) {
            const double root = std::sqrt(u * u + c2);
            return 0.5 * (u * root + c2 * std::asinh(u / std::sqrt(c2)));
        };
        return (F(a + b * tau) - F(a)) / b;
    }

private:
    System& sys_;
};

RICOCHET_REGISTER_PLUGIN(Dynamics, Sllod)

}  // namespace ricochet
