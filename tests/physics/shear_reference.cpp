// Sheared inelastic hard spheres (Lees-Edwards + SLLOD) against the reference study's viscosities
// (tests/data/paper_viscosity_subset.csv, N = 7200 in a 14.4:1:1 box), Bagnold scaling, and the refusal to
// report a viscosity without a steady state.
#include "ricochet/results.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

namespace {

struct ShearResult {
    double etaStress, etaStressErr, etaDissipation, etaDissipationErr, temperature, steady;
};

ShearResult runShear(double density, double alpha, double shearRate, std::uint64_t equilibrate,
                     std::uint64_t production, std::uint64_t seed, int nx = 72, int ny = 5, int nz = 5) {
    LatticeSpec spec;
    spec.cells = {nx, ny, nz};
    spec.density = density;
    spec.alpha = alpha;
    spec.shearRate = shearRate;
    spec.seed = seed;
    auto sys = makeLatticeState(spec);
    {
        Scheduler warmup(*sys);
        warmup.run(test::collisions(equilibrate));
        warmup.exportEvents();
    }
    const Results r = test::runAndReport(*sys, test::collisions(production));
    auto value = [&](const char* key) { return r.find(key)->values[0]; };
    auto error = [&](const char* key) { return r.find(key)->errors.empty() ? NAN : r.find(key)->errors[0]; };
    BOOST_TEST(test::minimumGap(*sys) > -1e-9);
    return {value("viscosity_stress"),      error("viscosity_stress"), value("viscosity_dissipation"),
            error("viscosity_dissipation"), value("temperature"),      value("steady_state")};
}

}  // namespace

BOOST_AUTO_TEST_SUITE(shear_reference)

// rho, alpha, reference eta (stress), reference eta (dissipation): tests/data/paper_viscosity_subset.csv.
struct ReferencePoint {
    double rho, alpha, etaStress, etaDissipation;
};
const ReferencePoint kReference[] = {{0.4, 0.4, 0.1054, 0.1054},
                                     {0.4, 0.9, 0.480, 0.480},
                                     {0.7, 0.7, 0.4801, 0.4801},
                                     {0.9, 0.4, 0.643, 0.643},
                                     {0.9, 0.9, 2.86, 2.856}};

BOOST_AUTO_TEST_CASE(reference_viscosities_n7200) {
    for (const auto& ref : kReference) {
        // Equilibration scales with the number of collisions a particle needs to forget its start, ~1/(1-alpha^2).
        const std::uint64_t equilibrate = std::uint64_t(7200 * 60 / (1 - ref.alpha * ref.alpha));
        const auto r = runShear(ref.rho, ref.alpha, 1.0, equilibrate, 2500000, 7);
        BOOST_TEST_MESSAGE("rho " << ref.rho << " alpha " << ref.alpha << ": eta(stress) " << r.etaStress << " +- "
                                  << r.etaStressErr << ", eta(dissipation) " << r.etaDissipation << " +- "
                                  << r.etaDissipationErr << " (reference " << ref.etaStress << "), T* "
                                  << r.temperature);
        BOOST_TEST(r.steady == 1);
        BOOST_TEST(std::abs(r.etaStress / ref.etaStress - 1) < 0.03);
        BOOST_TEST(std::abs(r.etaDissipation / ref.etaDissipation - 1) < 0.03);
        // The same quantity measured two ways.
        BOOST_TEST(std::abs(r.etaStress / r.etaDissipation - 1) < 0.005);
    }
}

BOOST_AUTO_TEST_CASE(bagnold_scaling) {
    // Reduced viscosity eta* = eta sigma / (m gamma_dot) is independent of the shear rate.
    const auto slow = runShear(0.7, 0.7, 1.0, 1000000, 1500000, 3);
    const auto fast = runShear(0.7, 0.7, 2.0, 1000000, 1500000, 3);
    const double etaSlow = slow.etaStress, etaFast = fast.etaStress / 2.0;
    const double err = std::hypot(slow.etaStressErr, fast.etaStressErr / 2.0);
    BOOST_TEST_MESSAGE("eta* at gamma 1: " << etaSlow << ", at gamma 2: " << etaFast << " (combined error " << err
                                           << ")");
    BOOST_TEST(std::abs(etaSlow - etaFast) < 4 * err + 0.005 * etaSlow);
    BOOST_TEST(std::abs(slow.temperature - fast.temperature / 4.0) < 0.02 * slow.temperature);
}

BOOST_AUTO_TEST_CASE(elastic_shear_has_no_steady_state) {
    const auto r = runShear(0.5, 1.0, 1.0, 0, 1000000, 5, 18, 5, 5);
    BOOST_TEST(r.steady == 0);
    BOOST_TEST(std::isnan(r.etaStress));
    BOOST_TEST(std::isnan(r.etaDissipation));
}

BOOST_AUTO_TEST_SUITE_END()
