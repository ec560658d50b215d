// SquareWell: a pair is captured with the speed the well gives it, bounces off the rim when it cannot climb
// out, escapes with the speed it has left, and meets the core elastically; kinetic plus potential energy is
// kept to round-off over a long run, also with several steps and a shoulder; the captured pairs saved with
// the state give the same potential energy on reload, and a continued run is the uninterrupted one; bad steps
// and rows are named. Levels found from distances agree with all pairs counted one by one, also through
// sheared images; the Wells output's configurational temperature is the kinetic one at equilibrium, from
// about one sample per N events.
#include "expect_error.hpp"
#include "ricochet/generate/lattice.hpp"
#include "ricochet/results.hpp"
#include "ricochet/text_util.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>

using namespace ricochet;

namespace {

double value(const Results& r, const std::string& section, const std::string& name) {
    for (const auto& e : r.entries())
        if (e.section == section && e.name == name) return e.values.at(0);
    BOOST_FAIL("no " << section << "." << name << " in the results");
    return NAN;
}

bool has(const Results& r, const std::string& section, const std::string& name) {
    for (const auto& e : r.entries())
        if (e.section == section && e.name == name) return true;
    return false;
}

void makeWell(System& sys, const std::string& steps) {
    ptree element;
    element.put("<xmlattr>.type", "SquareWell");
    element.put("<xmlattr>.steps", steps);
    addPluginFromTree(sys, "Interaction", element, "test: ");
    sys.pendingEvents.clear();
}

double totalEnergy(const System& sys) { return test::kineticEnergy(sys) + sys.interaction->storedEnergy(); }

/// Puts particles 0 and 1 at distance d along x (0 in front), with relative velocity u x (u < 0: approaching).
void placePair(System& sys, double d, double u) {
    Particle& a = sys.particles[0];
    Particle& b = sys.particles[1];
    a.t = b.t = sys.now;
    a.r = 0.5 * sys.boundary->length();
    b.r = a.r - Vec3(d, 0, 0);
    a.v = Vec3(u, 0.25, 0);
    b.v = Vec3(0, 0.25, 0);
}

double relativeSpeed(const System& sys) { return (sys.particles[0].v - sys.particles[1].v).x(); }

}  // namespace

BOOST_AUTO_TEST_SUITE(square_well)

BOOST_AUTO_TEST_CASE(capture_bounce_release_and_core) {
    auto sys = test::lattice(2, 2, 2, 0.001);  // N = 32, far apart: no pair inside the well
    makeWell(*sys, "1.5:1");
    BOOST_TEST(sys->interaction->storedEnergy() == 0.0);
    BOOST_TEST(sys->interaction->range() == 1.5, boost::test_tools::tolerance(1e-8));
    CollisionRecord rec;
    // Captured: mu = 1/2, so the radial speed grows from 1 to sqrt(1 + 2 epsilon / mu) = sqrt(5).
    placePair(*sys, 1.5, -1);
    double e0 = totalEnergy(*sys);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == -std::sqrt(5.0), boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == -1.0);
    BOOST_TEST(totalEnergy(*sys) == e0, boost::test_tools::tolerance(1e-14));
    // Too slow to climb out (radial kinetic energy 1/16 < 1): bounced back in, still captured.
    placePair(*sys, 1.5, 0.5);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == -0.5, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == -1.0);
    // The core, inside the well: elastic.
    placePair(*sys, 1.0, -0.7);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == 0.7, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == -1.0);
    // Fast enough: out, with the radial speed sqrt(9 - 4) = sqrt(5).
    placePair(*sys, 1.5, 3);
    e0 = totalEnergy(*sys);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == std::sqrt(5.0), boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == 0.0);
    BOOST_TEST(totalEnergy(*sys) == e0, boost::test_tools::tolerance(1e-14));
    // The impulse is in the record, along the line of centres (the virial counts it).
    BOOST_TEST(rec.impulse.y() == 0.0);
    BOOST_TEST(rec.energyLoss == 0.0);

    // A repulsive shoulder of height 1: a slow pair bounces off it, a fast one climbs it and slows down.
    makeWell(*sys, "1.5:-1");
    placePair(*sys, 1.5, -1);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == 1.0, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == 0.0);
    placePair(*sys, 1.5, -3);
    BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
    BOOST_TEST(relativeSpeed(*sys) == -std::sqrt(5.0), boost::test_tools::tolerance(1e-14));
    BOOST_TEST(sys->interaction->storedEnergy() == 1.0);
}

BOOST_AUTO_TEST_CASE(energy_is_conserved_over_a_long_run) {
    for (const char* steps : {"1.5:1", "2:0.5 1.5:1 1.2:-0.3"}) {
        auto sys = test::lattice(5, 5, 5, 0.5, 1.0, 4);  // N = 500
        makeWell(*sys, steps);
        addPluginSpec(*sys, "Output", "Wells");
        const double e0 = totalEnergy(*sys), k0 = test::kineticEnergy(*sys);
        Scheduler scheduler(*sys);
        scheduler.run(test::collisions(400000));
        scheduler.exportEvents();
        Results r;
        scheduler.report(r);
        const double drift = (totalEnergy(*sys) - e0) / k0;
        BOOST_TEST_MESSAGE(steps << ": relative energy change " << drift << ", U/N "
                                 << value(r, "Wells", "potential_energy_per_particle") << ", captures "
                                 << value(r, "Wells", "captures") << ", bounces out "
                                 << value(r, "Wells", "bounces_out"));
        BOOST_TEST(std::abs(drift) < 1e-11);
        BOOST_TEST(std::abs(value(r, "Thermo", "energy_relative_change")) < 1e-11);
        BOOST_TEST(!has(r, "Thermo", "energy_input_rate"));  // an exchange with the wells, not a driving
        BOOST_TEST(value(r, "Thermo", "cooling") == 0.0);
        BOOST_TEST(value(r, "Wells", "captures") > 0);
        BOOST_TEST(value(r, "Wells", "bounces_out") > 0);
        BOOST_TEST(test::minimumGap(*sys) > -1e-10);
        // The saved captured pairs give the same potential energy, bit for bit.
        const std::string dir = test::temporaryDirectory("square_well_energy");
        saveState(*sys, dir + "/state.xml");
        auto again = loadState(dir + "/state.xml");
        BOOST_TEST(again->interaction->storedEnergy() == sys->interaction->storedEnergy());
        std::filesystem::remove_all(dir);
    }
}

BOOST_AUTO_TEST_CASE(continuation_is_exact) {
    const std::string dir = test::temporaryDirectory("square_well_resume");
    auto make = [] {
        auto sys = test::lattice(4, 4, 4, 0.5, 1.0, 6);
        makeWell(*sys, "1.6:1 1.3:0.5");
        return sys;
    };
    const std::string oneGo = test::runInPieces(dir, make, {30000}, "one");
    const std::string pieces = test::runInPieces(dir, make, {9000, 1, 20999}, "pieces");
    BOOST_TEST(oneGo == pieces, test::firstDifference(oneGo, pieces));
    BOOST_TEST(oneGo.find("<CapturedPairs>") != std::string::npos);
    std::filesystem::remove_all(dir);
}

// The cell grid that sets the levels from distances (and counts Wells' shells) finds every pair within the
// outermost step: in a plain box, and in a sheared one whose images have slid by a fraction of the box; with
// three or more cells along every axis (the half stencil), and with one along some (every neighbour, nearest
// images).
BOOST_AUTO_TEST_CASE(levels_from_distances_find_every_pair) {
    const std::vector<std::pair<std::array<int, 3>, double>> boxes{
        {{6, 5, 4}, 0.0}, {{6, 5, 4}, 1.3}, {{6, 2, 2}, 0.0}, {{6, 2, 2}, 1.3}, {{2, 2, 2}, 0.0}};
    for (const auto& [cells, shearRate] : boxes) {
        LatticeSpec spec;
        spec.cells = cells;
        spec.density = 0.4;
        spec.shearRate = shearRate;
        spec.seed = 8;
        auto sys = makeLatticeState(spec);
        test::runAndExport(*sys, test::collisions(20000));  // a fluid, the images slid
        const double lambda = 1.7;
        makeWell(*sys, formatDouble(lambda) + ":1");
        std::size_t pairs = 0;
        for (std::uint32_t i = 0; i < sys->size(); ++i)
            for (std::uint32_t j = i + 1; j < sys->size(); ++j) {
                Vec3 dr = sys->particles[i].positionAt(sys->now) - sys->particles[j].positionAt(sys->now);
                Vec3 dv = Vec3::Zero();
                sys->boundary->minimumImage(dr, dv, sys->now);
                if (dr.squaredNorm() < lambda * lambda) ++pairs;
            }
        BOOST_TEST_MESSAGE("cells " << cells[0] << "," << cells[1] << "," << cells[2] << ", shear rate " << shearRate
                                    << ", offset " << sys->boundary->offset(sys->now) << ": " << pairs
                                    << " pairs within the well");
        BOOST_TEST(pairs > sys->size());
        BOOST_TEST(sys->interaction->storedEnergy() == -double(pairs), "cells " << cells[1] << ", shear " << shearRate);
    }
}

// At equilibrium the jump of g(r) at the step gives the temperature (N = 500, n sigma^3 = 0.5, kT = 1.5,
// 4e5 events: about 800 samples, an error near 1.5 %); the samples come about every N events.
BOOST_AUTO_TEST_CASE(configurational_temperature_is_the_kinetic_one) {
    auto sys = test::lattice(5, 5, 5, 0.5, 1.0, 12);
    for (auto& p : sys->particles) p.v *= std::sqrt(1.5);
    makeWell(*sys, "1.5:1");
    addPluginSpec(*sys, "Output", "Wells");
    addPluginSpec(*sys, "SystemEvent", "Andersen:temperature=1.5,rate=0.5");
    sys->pendingEvents.clear();
    test::runAndExport(*sys, test::collisions(50000));
    Scheduler scheduler(*sys);
    const std::uint64_t events = 400000;
    scheduler.run(test::collisions(events));
    Results r;
    scheduler.report(r);
    const double conf = value(r, "Wells", "configurational_temperature");
    const double error = r.find("configurational_temperature")->errors.at(0);
    const double kinetic = value(r, "Wells", "kinetic_temperature");
    const double samples = value(r, "Wells", "configurational_samples");
    BOOST_TEST_MESSAGE("kT_conf = " << conf << " +- " << error << " (from shells of 2w alone "
                                    << value(r, "Wells", "configurational_temperature_shell")
                                    << "), kT_kin = " << kinetic << ", " << samples << " samples");
    BOOST_TEST(error > 0);
    BOOST_TEST(error < 0.04 * kinetic);
    BOOST_TEST(std::abs(conf - kinetic) < 4 * error);
    BOOST_TEST(std::abs(kinetic / 1.5 - 1) < 0.02);
    BOOST_TEST(samples > 0.5 * double(events) / double(sys->size()));
    BOOST_TEST(samples < 2.0 * double(events) / double(sys->size()));
    BOOST_TEST(value(r, "Wells", "shell_width") == 0.04);
}

// Steps closer than the shells: each step's shells are narrowed so that they fit, and one temperature is
// reported per step.
BOOST_AUTO_TEST_CASE(close_steps_get_narrower_shells) {
    auto sys = test::lattice(4, 4, 4, 0.5, 1.0, 3);
    makeWell(*sys, "1.5:1 1.44:0.5");
    addPluginSpec(*sys, "Output", "Wells");
    sys->pendingEvents.clear();
    const Results r = test::runAndReport(*sys, test::collisions(20000));
    BOOST_TEST(value(r, "Wells", "shell_width") == 0.015, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(has(r, "Wells", "configurational_temperature_1"));
    BOOST_TEST(has(r, "Wells", "configurational_temperature_2"));
}

// Under shear the samples go on through the sheared images, and the results say that the pair distribution is
// not that of equilibrium.
BOOST_AUTO_TEST_CASE(sheared_wells_say_so) {
    LatticeSpec spec;
    spec.cells = {6, 5, 4};
    spec.density = 0.4;
    spec.shearRate = 0.5;
    auto sys = makeLatticeState(spec);
    makeWell(*sys, "1.5:1");
    addPluginSpec(*sys, "Output", "Wells");
    sys->pendingEvents.clear();
    const Results r = test::runAndReport(*sys, test::collisions(20000));
    BOOST_TEST(value(r, "Wells", "configurational_samples") > 10);
    BOOST_TEST(test::contains(r.toXml(), "sheared: the pair distribution is not that of equilibrium"));
}

BOOST_AUTO_TEST_CASE(bad_steps_and_rows_are_named) {
    auto sys = test::lattice(2, 2, 2, 0.1);
    auto attempt = [&](const std::string& steps, const std::string& rows) {
        return test::inputErrorOf([&] {
            ptree element;
            element.put("<xmlattr>.type", "SquareWell");
            element.put("<xmlattr>.steps", steps);
            if (!rows.empty()) element.put("CapturedPairs", rows);
            addPluginFromTree(*sys, "Interaction", element, "scene.xml: ");
        });
    };
    for (const std::string steps : {"1.5", "0.9:1", "1.5:x", "1.5:0", "1.5:1 1.5:2", " "}) {
        const std::string message = attempt(steps, "");
        BOOST_TEST(test::contains(message, "steps"), message);
    }
    const std::string pair = attempt("1.5:1", "0 99 1\n");
    BOOST_TEST(test::contains(pair, "CapturedPairs"), pair);
    BOOST_TEST(test::contains(pair, "99"), pair);
    const std::string level = attempt("1.5:1", "0 1 2\n");
    BOOST_TEST(test::contains(level, "level 2"), level);
    const std::string output = test::inputErrorOf([&] {
        ptree element;
        element.put("<xmlattr>.type", "Wells");
        addPluginFromTree(*sys, "Output", element, "scene.xml: ");
    });
    BOOST_TEST(test::contains(output, "SquareWell"), output);
}

BOOST_AUTO_TEST_SUITE_END()
