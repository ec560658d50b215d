// The square-well fluid (lambda = 1.5, epsilon = 1) against two published results.
//  - Low density, kT = 2: the virial expansion to third order, exact there. B2 = b [1 - (lambda^3 - 1) x] with
//    b = 2 pi sigma^3 / 3 and x = exp(epsilon / kT) - 1; B3 = (b^2 / 8) [5 - c1 x - c2 x^2 - c3 x^3] with
//    c1 = lambda^6 - 18 lambda^4 + 32 lambda^3 - 15, c2 = 2 lambda^6 - 36 lambda^4 + 32 lambda^3 + 18 lambda^2 -
//    16, c3 = 6 lambda^6 - 18 lambda^4 + 18 lambda^2 - 6 (Kihara 1943; Barker & Henderson, Rev. Mod. Phys. 48,
//    587 (1976); checked here against a Monte Carlo integration of the three-body cluster to 0.4 %). Then
//    Z = 1 + B2 n + B3 n^2 and U/N = n dB2/dbeta + (n^2/2) dB3/dbeta; the fourth order, left out, is of order
//    1e-3 in Z at n = 0.05 (the tolerances allow for it).
//  - n sigma^3 = 0.5, kT = 1, N = 1372: the mean free time that DynamO's own test of this system asserts,
//    0.0368185 within 5 % (src/dynamo/tests/squarewell_test.cpp, NVT_Simulation), counted as DynamO counts it:
//    N t / (2 pair events + thermostat resets). DynamO's Andersen thermostat tunes its rate so that resets are
//    5 % of its events; here the rate is set to give the same share (0.7 per particle per unit time).
// At both points the configurational temperature of the Wells output, from the jump of g(r) at the step
// (g(lambda sigma-) / g(lambda sigma+) = exp(epsilon / kT)), equals the kinetic one within 3.5 of its errors,
// and those errors are below 3 % of kT.
#include "ricochet/results.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

namespace {

const Results::Entry& entry(const Results& r, const std::string& section, const std::string& name) {
    for (const auto& e : r.entries())
        if (e.section == section && e.name == name) return e;
    BOOST_FAIL("no " << section << "." << name << " in the results");
    throw;
}

/// A thermostatted square-well fluid, equilibrated, then averaged over `collisions`.
Results run(int cells, double density, double temperature, double rate, std::uint64_t equilibrate,
            std::uint64_t collisions, std::uint64_t seed) {
    auto sys = test::lattice(cells, cells, cells, density, 1.0, seed);
    for (auto& p : sys->particles) p.v *= std::sqrt(temperature);
    addPluginSpec(*sys, "Interaction", "SquareWell:steps=1.5:1");
    addPluginSpec(*sys, "Output", "Wells");
    addPluginSpec(*sys, "SystemEvent",
                  "Andersen:temperature=" + std::to_string(temperature) + ",rate=" + std::to_string(rate));
    sys->pendingEvents.clear();
    test::runAndExport(*sys, test::collisions(equilibrate));
    const Results r = test::runAndReport(*sys, test::collisions(collisions));
    return r;
}

/// The Wells output's configurational temperature against its kinetic one.
void expectConfigurationalTemperature(const Results& r) {
    const auto& conf = entry(r, "Wells", "configurational_temperature");
    const auto& kinetic = entry(r, "Wells", "kinetic_temperature");
    BOOST_TEST_MESSAGE("kT_conf = " << conf.values[0] << " +- " << conf.errors[0] << " (shells of 2w alone: "
                                    << entry(r, "Wells", "configurational_temperature_shell").values[0] << " +- "
                                    << entry(r, "Wells", "configurational_temperature_shell").errors[0]
                                    << "), kT_kin = " << kinetic.values[0] << " +- " << kinetic.errors[0] << ", "
                                    << entry(r, "Wells", "configurational_samples").values[0] << " samples");
    BOOST_TEST(conf.errors[0] > 0);
    BOOST_TEST(conf.errors[0] < 0.03 * kinetic.values[0]);
    BOOST_TEST(std::abs(conf.values[0] - kinetic.values[0]) < 3.5 * std::hypot(conf.errors[0], kinetic.errors[0]));
}

}  // namespace

BOOST_AUTO_TEST_SUITE(square_well_fluid)

BOOST_AUTO_TEST_CASE(virial_expansion_at_low_density) {
    const double lambda = 1.5, T = 2, n = 0.05, beta = 1 / T;
    const double b = 2 * M_PI / 3, x = std::exp(beta) - 1, dx = std::exp(beta);  // dx/dbeta (epsilon = 1)
    const double l2 = lambda * lambda, l3 = l2 * lambda, l4 = l2 * l2, l6 = l3 * l3;
    const double c1 = l6 - 18 * l4 + 32 * l3 - 15, c2 = 2 * l6 - 36 * l4 + 32 * l3 + 18 * l2 - 16;
    const double c3 = 6 * l6 - 18 * l4 + 18 * l2 - 6;
    const double B2 = b * (1 - (l3 - 1) * x), B3 = b * b / 8 * (5 - c1 * x - c2 * x * x - c3 * x * x * x);
    const double dB2 = -b * (l3 - 1) * dx, dB3 = b * b / 8 * (-c1 - 2 * c2 * x - 3 * c3 * x * x) * dx;
    const double Z = 1 + B2 * n + B3 * n * n, U = n * dB2 + n * n / 2 * dB3;
    const Results r = run(8, n, T, 0.2, 200000, 3000000, 21);  // N = 2048
    const auto& z = entry(r, "Thermo", "compressibility_factor");
    const auto& u = entry(r, "Wells", "potential_energy_per_particle");
    const auto& t = entry(r, "Thermo", "temperature");
    BOOST_TEST_MESSAGE("n = " << n << ", kT = " << t.values[0] << ": Z = " << z.values[0] << " +- " << z.errors[0]
                              << " (virial " << Z << "), U/N = " << u.values[0] << " +- " << u.errors[0] << " (virial "
                              << U << ")");
    BOOST_TEST(std::abs(t.values[0] / T - 1) < 0.01);
    BOOST_TEST(std::abs(z.values[0] - Z) < 0.003);
    BOOST_TEST(std::abs(u.values[0] / U - 1) < 0.01);
    expectConfigurationalTemperature(r);
}

BOOST_AUTO_TEST_CASE(dynamo_mean_free_time) {
    const double rate = 0.7;
    const Results r = run(7, 0.5, 1.0, rate, 300000, 1500000, 22);  // N = 1372, as DynamO's test
    // Resets per particle per unit time: the rate (the plugin's own count runs from the equilibration on).
    const double pairsPerParticle = 1 / (2 * entry(r, "Thermo", "mean_free_time").values[0]);
    const double mft = 1 / (2 * pairsPerParticle + rate);
    const double share = rate / (rate + pairsPerParticle);
    BOOST_TEST_MESSAGE("mean free time (DynamO's count) "
                       << mft << ", DynamO's test 0.0368185; kT = " << entry(r, "Thermo", "temperature").values[0]
                       << ", U/N = " << entry(r, "Wells", "potential_energy_per_particle").values[0]
                       << ", Z = " << entry(r, "Thermo", "compressibility_factor").values[0]);
    BOOST_TEST(std::abs(share - 0.05) < 0.005);  // DynamO's share of thermostat events
    BOOST_TEST(std::abs(mft / 0.0368185 - 1) < 0.05);
    expectConfigurationalTemperature(r);
}

BOOST_AUTO_TEST_SUITE_END()
