// Rough inelastic spheres without shear reach the homogeneous cooling state of Huthmann & Zippelius, Phys. Rev.
// E 56, R6275 (1997) and Luding, Huthmann, McNamara & Zippelius, Phys. Rev. E 58, 3416 (1998): the ratio
// R = T_rot / T_tr of rotational to translational temperature settles at the root of
// B R^2 + (C - A) R - B = 0, and T_tr then cools by Haff's law at their rate, in collisions per particle tau:
// d ln T_tr / d tau = -(4/3)(A - B R), with eta = kappa (1 + beta) / (2 (1 + kappa)),
// A = (1 - alpha^2)/4 + eta (1 - eta), B = eta^2 / kappa, C = (eta / kappa)(1 - eta / kappa)
// (doc/scenes.md, "Rough spheres", derives them; beta = -1 gives the smooth rate -(1 - alpha^2)/3).
#include "ricochet/results.hpp"
#include "ricochet/text_util.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

namespace {

struct Prediction {
    double ratio, rate;
};

Prediction homogeneousCooling(double alpha, double beta, double kappa) {
    const double eta = kappa * (1 + beta) / (2 * (1 + kappa));
    const double A = (1 - alpha * alpha) / 4 + eta * (1 - eta), B = eta * eta / kappa;
    const double C = eta / kappa * (1 - eta / kappa);
    const double d = (A - C) / (2 * B), ratio = d + std::sqrt(d * d + 1);
    return {ratio, -4.0 / 3.0 * (A - B * ratio)};
}

/// Runs rough spheres from an elastic melt of smooth ones and measures R and the slope of ln T_tr against tau,
/// both over tau in (from, to]. The spins start at rest, or (`startAtTheory`, where R relaxes slowly) drawn at
/// the predicted ratio.
void checkCooling(double alpha, double beta, double kappa, double from, double to, bool startAtTheory,
                  double ratioTolerance) {
    auto sys = test::lattice(10, 10, 10, 0.2, 1.0, 11);  // N = 4000
    test::runAndExport(*sys, test::collisions(40000));
    ptree element;
    element.put("<xmlattr>.type", "RoughHardSphere");
    element.put("<xmlattr>.alpha", formatDouble(alpha));
    element.put("<xmlattr>.beta", formatDouble(beta));
    element.put("<xmlattr>.kappa", formatDouble(kappa));
    const double start = 2 * test::kineticEnergy(*sys) / (3 * double(sys->size()));
    if (startAtTheory)
        element.put("<xmlattr>.rotational_temperature",
                    formatDouble(start * homogeneousCooling(alpha, beta, kappa).ratio));
    addPluginFromTree(*sys, "Interaction", element, "test: ");
    sys->pendingEvents.clear();
    const double n = double(sys->size());
    Scheduler scheduler(*sys);
    double sxx = 0, sxy = 0, sx = 0, sy = 0, ratioSum = 0;
    int points = 0;
    for (int k = 1; 0.5 * k <= to; ++k) {
        scheduler.run(test::collisions(std::uint64_t(0.5 * n / 2 * k) - scheduler.runCollisions()));
        const double tau = 2.0 * double(scheduler.runCollisions()) / n;
        if (tau <= from) continue;
        const double translational = 2 * test::kineticEnergy(*sys) / (3 * n);
        const double rotational = 2 * sys->interaction->storedEnergy() / (3 * n);
        const double x = tau, y = std::log(translational);
        sxx += x * x, sxy += x * y, sx += x, sy += y, ++points;
        ratioSum += rotational / translational;
    }
    const double slope = (points * sxy - sx * sy) / (points * sxx - sx * sx);
    const double ratio = ratioSum / points;
    const Prediction p = homogeneousCooling(alpha, beta, kappa);
    BOOST_TEST_MESSAGE("alpha " << alpha << ", beta " << beta << ", kappa " << kappa << ": T_rot/T_tr " << ratio
                                << " (theory " << p.ratio << "), d ln T_tr / d tau " << slope << " (theory " << p.rate
                                << ")");
    BOOST_TEST(std::abs(ratio / p.ratio - 1) < ratioTolerance);
    BOOST_TEST(std::abs(slope / p.rate - 1) < 0.04);
    BOOST_TEST(test::minimumGap(*sys) > -1e-10);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(rough_cooling)

// The theory assumes Maxwellian velocities and spins, uncorrelated; MD finds T_rot/T_tr a few per cent lower
// where the spins matter most (beta around 0 to 0.6), as Brilliantov et al., Phys. Rev. Lett. 98, 128001
// (2007) found from the correlation of translation and rotation, and close to it for nearly smooth spheres.
// Measured here: -1.7 % (beta = 0.6), -2.9 % (0), +0.9 % (-0.6); the rates agree to 1-3 %.

// From spins at rest the ratio approaches from below; it relaxes at about (4/3)(C - A + 2 B R) = 0.35 per
// collision per particle, and collective flow builds up in the cooling gas later on (it counts in T_tr):
// the window is the first stretch after the approach.
BOOST_AUTO_TEST_CASE(rough_spheres_from_rest) { checkCooling(0.95, 0.6, 0.4, 10, 22, false, 0.06); }

BOOST_AUTO_TEST_CASE(rough_spheres) { checkCooling(0.95, 0.6, 0.4, 4, 16, true, 0.035); }

BOOST_AUTO_TEST_CASE(sticking_spheres) { checkCooling(0.9, 0.0, 0.4, 4, 16, true, 0.04); }

BOOST_AUTO_TEST_CASE(nearly_smooth_spheres) { checkCooling(0.9, -0.6, 0.4, 4, 16, true, 0.03); }

// Sheared rough spheres: in a steady state the spins do not change on average, so the collisions' torques
// cancel and the antisymmetric part of the stress vanishes: Shear's P_xy and P_yx agree (their difference is
// the change of the total spin over the run, bounded, over the run's length), and the viscosity from the
// stress equals the one from the dissipation, which counts the energy lost to friction too. No published
// value of the viscosity of rough spheres at this state point was found to set against it.
BOOST_AUTO_TEST_CASE(sheared_rough_spheres_have_a_symmetric_stress) {
    LatticeSpec spec;
    spec.cells = {6, 6, 6};  // N = 864
    spec.density = 0.3;
    spec.alpha = 0.9;
    spec.shearRate = 1;
    spec.seed = 4;
    auto sys = makeLatticeState(spec);
    addPluginSpec(*sys, "Interaction", "RoughHardSphere:alpha=0.9,beta=0.5");
    sys->pendingEvents.clear();
    test::runAndExport(*sys, test::collisions(400000));
    const Results r = test::runAndReport(*sys, test::collisions(1500000));
    const Results::Entry* P = nullptr;
    double stress = NAN, dissipation = NAN, error = NAN, steady = NAN;
    for (const auto& e : r.entries()) {
        if (e.section != "Shear") continue;
        if (e.name == "pressure_tensor") P = &e;
        if (e.name == "viscosity_stress") stress = e.values[0], error = e.errors[0];
        if (e.name == "viscosity_dissipation") dissipation = e.values[0];
        if (e.name == "steady_state") steady = e.values[0];
    }
    BOOST_REQUIRE(P);
    const double xy = P->values[3], yx = P->values[1];  // column-major
    BOOST_TEST_MESSAGE("P_xy " << xy << ", P_yx " << yx << "; viscosity from the stress " << stress << " +- " << error
                               << ", from the dissipation " << dissipation);
    BOOST_TEST(steady == 1.0);
    BOOST_TEST(std::abs(xy - yx) < 1e-4 * std::abs(xy));
    BOOST_TEST(std::abs(stress - dissipation) < 3 * error);
}

BOOST_AUTO_TEST_SUITE_END()
