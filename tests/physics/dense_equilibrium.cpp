// Dense elastic hard spheres (n sigma^3 = 0.8, packing fraction 0.419) with the NeighbourList neighbourhood,
// which `init` picks at this density: the equation of state and the exact collision-rate relation.
#include "ricochet/results.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(dense_equilibrium)

/// Kolafa-Labik-Malijevsky equation of state, Z = [1 + eta + eta^2 - (2/3) eta^3 (1 + eta)] / (1 - eta)^3
/// (3.2695 at n sigma^3 = 0.5, as tests/physics/elastic_equilibrium.cpp uses; accurate to ~0.05 % in the fluid).
double zKLM(double density) {
    const double eta = M_PI / 6 * density;
    return (1 + eta + eta * eta - 2.0 / 3.0 * eta * eta * eta * (1 + eta)) / std::pow(1 - eta, 3);
}

BOOST_AUTO_TEST_CASE(compressibility_n4000_rho08_neighbour_lists) {
    auto sys = test::lattice(10, 10, 10, 0.8, 1.0, 3);  // N = 4000
    BOOST_REQUIRE(sys->neighbourhood->type() == "NeighbourList");
    {
        Scheduler melt(*sys);  // the FCC start melts (freezing is at 0.94)
        melt.run(test::collisions(600000));
    }
    Scheduler production(*sys);
    production.run(test::collisions(3000000));
    Results r;
    production.report(r);
    const double Z = r.find("compressibility_factor")->values[0];
    const double Zerr = r.find("compressibility_factor")->errors[0];
    const double tau = r.find("mean_free_time")->values[0];
    const double T = r.find("temperature")->values[0];
    const double reference = zKLM(0.8);
    BOOST_TEST_MESSAGE("Z = " << Z << " +- " << Zerr << " (KLM " << reference << "), mean free time " << tau);
    BOOST_TEST(std::abs(Z - reference) / reference < 0.005);
    BOOST_TEST(Zerr < 0.005 * reference / 3);
    const double predicted = std::sqrt(M_PI / T) / (6 * (Z - 1));
    BOOST_TEST(std::abs(tau - predicted) / predicted < 0.01);
    BOOST_TEST(std::abs(r.find("energy_relative_change")->values[0]) < 1e-10);
    BOOST_TEST(test::minimumGap(*sys) > -1e-10);
}

BOOST_AUTO_TEST_SUITE_END()
