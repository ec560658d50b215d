// Inelastic hard spheres without shear cool by Haff's law. In collisions per particle tau:
// T(tau) = T0 exp(-(1 - alpha^2) tau / 3) (../shared/reference/README.md, section 7).
#include "ricochet/results.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(homogeneous_cooling)

BOOST_AUTO_TEST_CASE(haff_law_in_collisions_per_particle) {
    const double alpha = 0.95;
    auto sys = test::lattice(10, 10, 10, 0.2, 1.0, 11);  // N = 4000, elastic while it melts
    {
        Scheduler melt(*sys);
        StopCondition stop;
        stop.collisions = 40000;
        melt.run(stop);
        melt.exportEvents();
    }
    // Same state, now inelastic: rebuild the interaction with the new alpha.
    ptree element;
    element.put("<xmlattr>.type", "HardSphere");
    element.put("<xmlattr>.alpha", alpha);
    addPluginFromTree(*sys, "Interaction", element, "test: ");
    sys->pendingEvents.clear();

    const double n = double(sys->size());
    const double T0 = 2 * test::kineticEnergy(*sys) / (3 * n);
    Scheduler scheduler(*sys);
    // Least-squares slope of ln T against collisions per particle, over tau in (0, 12].
    double sxx = 0, sxy = 0, sx = 0, sy = 0;
    int points = 0;
    for (int k = 1; k <= 24; ++k) {
        StopCondition stop;
        stop.collisions = std::uint64_t(0.5 * n / 2 * k) - scheduler.runCollisions();  // 0.5 per particle per step
        scheduler.run(stop);
        const double tau = 2.0 * double(scheduler.runCollisions()) / n;
        const double T = 2 * test::kineticEnergy(*sys) / (3 * n);
        const double x = tau, y = std::log(T / T0);
        sxx += x * x, sxy += x * y, sx += x, sy += y, ++points;
    }
    const double slope = (points * sxy - sx * sy) / (points * sxx - sx * sx);
    const double haff = -(1 - alpha * alpha) / 3;
    BOOST_TEST_MESSAGE("d ln T / d tau = " << slope << ", Haff (Maxwellian) " << haff);
    BOOST_TEST(std::abs(slope / haff - 1) < 0.03);
}

BOOST_AUTO_TEST_CASE(energy_lost_equals_sum_of_collision_losses) {
    auto sys = test::lattice(7, 7, 7, 0.5, 0.8, 3);
    const double e0 = test::kineticEnergy(*sys);
    Scheduler scheduler(*sys);
    StopCondition stop;
    stop.collisions = 200000;
    scheduler.run(stop);
    Results r;
    scheduler.report(r);
    const double lost = r.find("energy_loss_per_collision")->values[0] * 200000;
    const double e1 = test::kineticEnergy(*sys);
    BOOST_TEST(std::abs((e0 - e1) - lost) / e0 < 1e-10);
    BOOST_TEST(test::minimumGap(*sys) > -1e-10);
}

BOOST_AUTO_TEST_SUITE_END()
