// Elastic hard spheres at equilibrium against the equation of state and exact kinetic relations.
#include "ricochet/results.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(elastic_equilibrium)

// Kolafa-Labik-Malijevsky at n sigma^3 = 0.5 (../shared/reference/README.md, section 2).
constexpr double kZ_KLM_05 = 3.2695;

BOOST_AUTO_TEST_CASE(compressibility_and_mean_free_time_n1372_rho05) {
    auto sys = test::lattice(7, 7, 7, 0.5);
    Scheduler scheduler(*sys);
    StopCondition equilibrate;
    equilibrate.collisions = 200000;
    scheduler.run(equilibrate);
    Scheduler production(*sys);  // fresh statistics
    StopCondition stop;
    stop.collisions = 3000000;
    production.run(stop);
    Results r;
    production.report(r);
    const double Z = r.find("compressibility_factor")->values[0];
    const double Zerr = r.find("compressibility_factor")->errors[0];
    const double tau = r.find("mean_free_time")->values[0];
    const double T = r.find("temperature")->values[0];
    BOOST_TEST_MESSAGE("Z = " << Z << " +- " << Zerr << ", mean free time = " << tau << ", T = " << T);
    // Z within 0.5 % of KLM (the statistical error at this length is ~0.05 %, so this can fail).
    BOOST_TEST(std::abs(Z - kZ_KLM_05) / kZ_KLM_05 < 0.005);
    BOOST_TEST(Zerr < 0.005 * kZ_KLM_05 / 3);
    // Exact relation between collision rate and contact value: t = sigma sqrt(pi m / kT) / [6 (Z - 1)].
    const double predicted = std::sqrt(M_PI / T) / (6 * (Z - 1));
    BOOST_TEST(std::abs(tau - predicted) / predicted < 0.01);
    // Elastic: kinetic energy is conserved exactly up to round-off.
    BOOST_TEST(std::abs(r.find("energy_relative_change")->values[0]) < 1e-10);
}

BOOST_AUTO_TEST_CASE(conservation_over_a_million_collisions) {
    auto sys = test::lattice(7, 7, 7, 0.5, 1.0, 5);
    const double e0 = test::kineticEnergy(*sys);
    const Vec3 p0 = sys->totalMomentum();
    Scheduler scheduler(*sys);
    StopCondition stop;
    stop.collisions = 1000000;
    scheduler.run(stop);
    const double e1 = test::kineticEnergy(*sys);
    const Vec3 p1 = sys->totalMomentum();
    // Momentum scale: sum of |m v| ~ N sqrt(3 kT / m).
    const double momentumScale = double(sys->size()) * std::sqrt(3.0);
    BOOST_TEST(std::abs(e1 - e0) / e0 < 1e-10);
    BOOST_TEST((p1 - p0).norm() / momentumScale < 1e-10);
    const double gap = test::minimumGap(*sys);
    BOOST_TEST_MESSAGE("relative energy change " << (e1 - e0) / e0 << ", minimum gap " << gap);
    BOOST_TEST(gap > -1e-10);
}

BOOST_AUTO_TEST_SUITE_END()
