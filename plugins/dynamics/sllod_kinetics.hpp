#pragma once
// Closed-form free-flight maths of simple shear without forces (SLLOD): the peculiar velocity drifts as
// V_x(t) = V_x(0) - g V_y t, the other components are constant. Shared by SLLOD (MD) and ShearedSamples
// (DSMC); see section 4 of the physics reference.
#include "ricochet/particle.hpp"

#include <cmath>

namespace ricochet::sllod {

/// Advances K = sum m V V over a flight of length tau at strain rate g and adds its exact time integral.
inline void advanceKinetic(double g, Mat3& K, double tau, Mat3& integral) {
    const double t2 = tau * tau, t3 = t2 * tau;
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

/// Length of the path relative to the flow over a flight of length tau that ends with peculiar velocity V.
inline double flightLength(double g, const Vec3& V, double tau) {
    // |V(s)| over the flight, s = time before its end: V_x = a + b s, the other components constant c.
    const double a = V.x(), b = g * V.y(), c2 = V.y() * V.y() + V.z() * V.z();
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

}  // namespace ricochet::sllod
