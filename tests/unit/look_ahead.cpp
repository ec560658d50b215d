// The scheduler's look-ahead only prefetches: looking ahead or not (small systems do not, forced here with
// RICOCHET_LOOK_AHEAD), and spreading its requests over each event (as it does for large systems, forced here
// with RICOCHET_SPREAD_PREFETCHES), must leave every bit of the trajectory as it is, with both neighbourhoods,
// periodic and sheared; and a bad value of either variable is an error, not a guess.
#include "ricochet/generate/lattice.hpp"
#include "ricochet/errors.hpp"
#include "ricochet/internal/scheduler.hpp"
#include "ricochet/internal/state_file.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace ricochet;

namespace {

std::unique_ptr<System> scene(const std::string& neighbourhood, double shearRate) {
    LatticeSpec spec;
    spec.cells = shearRate > 0 ? std::array<int, 3>{12, 3, 3} : std::array<int, 3>{6, 6, 6};
    spec.density = shearRate > 0 ? 0.7 : 0.86;
    spec.alpha = shearRate > 0 ? 0.7 : 1.0;
    spec.shearRate = shearRate;
    spec.seed = 11;
    spec.neighbourhood = neighbourhood;
    return makeLatticeState(spec);
}

/// The particles after `collisions`, as the text a state file would hold.
std::string particlesAfter(const std::string& lookAhead, const std::string& spread, const std::string& neighbourhood,
                           double shearRate) {
    test::ScopedEnv ahead("RICOCHET_LOOK_AHEAD", lookAhead);
    test::ScopedEnv env("RICOCHET_SPREAD_PREFETCHES", spread);
    auto sys = scene(neighbourhood, shearRate);
    test::runAndExport(*sys, test::collisions(30000));
    std::string text;
    char hex[40];
    for (const Particle& p : sys->particles)
        for (double x : {p.r.x(), p.r.y(), p.r.z(), p.v.x(), p.v.y(), p.v.z(), p.t}) {
            std::snprintf(hex, sizeof hex, "%a ", x);  // every bit
            text += hex;
        }
    return text + std::to_string(sys->collisions);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(look_ahead)

BOOST_AUTO_TEST_CASE(looking_ahead_and_spreading_the_prefetches_change_nothing) {
    for (const char* neighbourhood : {"NeighbourList", "CellList"})
        for (double shear : {0.0, 1.0}) {
            BOOST_TEST_CONTEXT(neighbourhood << ", shear rate " << shear) {
                const std::string none = particlesAfter("off", "off", neighbourhood, shear);
                const std::string off = particlesAfter("on", "off", neighbourhood, shear);
                const std::string on = particlesAfter("on", "on", neighbourhood, shear);
                BOOST_TEST((off == none), test::firstDifference(none, off));
                BOOST_TEST((on == off), test::firstDifference(off, on));
            }
        }
}

BOOST_AUTO_TEST_CASE(small_systems_do_not_look_ahead_unless_told) {
    auto small = scene("NeighbourList", 0);  // N = 864
    BOOST_TEST(!Scheduler(*small).looksAhead());
    {
        test::ScopedEnv env("RICOCHET_LOOK_AHEAD", "on");
        BOOST_TEST(Scheduler(*small).looksAhead());
    }
    LatticeSpec spec;
    int cells = 1;  // the smallest lattice whose records reach twice this processor's L2
    while (4 * std::size_t(cells * cells * cells) * sizeof(Particle) < Scheduler::lookAheadFromBytes()) ++cells;
    spec.cells = {cells, cells, cells};
    spec.density = 0.86;
    auto large = makeLatticeState(spec);
    BOOST_TEST(large->size() * sizeof(Particle) >= Scheduler::lookAheadFromBytes());
    BOOST_TEST(Scheduler(*large).looksAhead());
    test::ScopedEnv env("RICOCHET_LOOK_AHEAD", "off");
    BOOST_TEST(!Scheduler(*large).looksAhead());
}

BOOST_AUTO_TEST_CASE(large_systems_spread_small_ones_do_not_unless_told) {
    auto small = scene("NeighbourList", 0);  // N = 864
    BOOST_TEST(!Scheduler(*small).spreadsPrefetches());
    {
        test::ScopedEnv env("RICOCHET_SPREAD_PREFETCHES", "on");
        BOOST_TEST(Scheduler(*small).spreadsPrefetches());
    }
    LatticeSpec spec;
    spec.cells = {32, 32, 32};  // N = 131 072: records of 8 MiB
    spec.density = 0.86;
    auto large = makeLatticeState(spec);
    BOOST_TEST(large->size() * sizeof(Particle) >= Scheduler::kSpreadFromBytes);
    BOOST_TEST(Scheduler(*large).spreadsPrefetches());
    test::ScopedEnv env("RICOCHET_SPREAD_PREFETCHES", "off");
    BOOST_TEST(!Scheduler(*large).spreadsPrefetches());
}

BOOST_AUTO_TEST_CASE(a_bad_value_is_refused) {
    for (const char* name : {"RICOCHET_LOOK_AHEAD", "RICOCHET_SPREAD_PREFETCHES"}) {
        BOOST_TEST_CONTEXT(name) {
            test::ScopedEnv env(name, "maybe");
            auto sys = scene("NeighbourList", 0);
            BOOST_CHECK_THROW(Scheduler scheduler(*sys), InputError);
        }
    }
}

BOOST_AUTO_TEST_SUITE_END()
