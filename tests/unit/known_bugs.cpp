// Reproducers of bugs found by the test suite, each disabled until it is fixed (run them with
// `unit_tests --run_test=known_bugs`). When a fix lands, enable the case (or move it into its topic's suite).
#include "ricochet/errors.hpp"
#include "ricochet/results.hpp"
#include "ricochet/scheduler.hpp"
#include "ricochet/state_file.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(known_bugs)

// CellList::saveParticleState() writes the built cell array, which is empty until build() runs (in the
// Scheduler constructor). A state with <Events> that is loaded and saved again without a Scheduler (a
// converter, a tool that edits a plugin, any library user) gets an empty <Cells> element, and the file it
// wrote can no longer be loaded: "<Neighbourhood><Cells>: expected N cell indices, read 0".
BOOST_AUTO_TEST_CASE(cell_list_state_lost_on_load_then_save) {
    const std::string dir = test::temporaryDirectory("known_bugs_cells");
    auto sys = test::lattice(3, 3, 3, 0.4, 1.0, 11);
    test::runAndExport(*sys, test::collisions(2000));
    saveState(*sys, dir + "/r.xml");
    auto loaded = loadState(dir + "/r.xml");
    saveState(*loaded, dir + "/s.xml");
    BOOST_TEST(test::readFile(dir + "/r.xml") == test::readFile(dir + "/s.xml"),
               test::firstDifference(test::readFile(dir + "/r.xml"), test::readFile(dir + "/s.xml")));
    BOOST_CHECK_NO_THROW(loadState(dir + "/s.xml"));
    std::filesystem::remove_all(dir);
}

// Scheduler::run() compares the stop condition with runCollisions_, which counts from the Scheduler's
// construction and is never reset, although StopCondition::collisions is documented as "stop after this
// many collisions in this run". A second run() on the same Scheduler therefore returns at once (and
// report() mixes the cumulative count with the last run's wall time). Outputs are restarted by the second
// run's onRunStart, so its results are NaN (no time elapsed).
BOOST_AUTO_TEST_CASE(second_run_on_one_scheduler_does_nothing) {
    auto sys = test::lattice(3, 3, 3, 0.4, 1.0, 5);
    Scheduler scheduler(*sys);
    scheduler.run(test::collisions(1000));
    BOOST_TEST(sys->collisions == 1000u);
    scheduler.run(test::collisions(1000));
    BOOST_TEST(sys->collisions == 2000u);
    Results r;
    scheduler.report(r);
    // A second run() continues the same run: statistics cover both pieces.
    BOOST_TEST(r.find("collisions")->values[0] == 2000.0);
    BOOST_TEST(std::isfinite(r.find("temperature")->values[0]));
}

// Scheduler::exportEvents() followed by a new Scheduler on the same in-memory System: the new Scheduler
// restores the pending events (System::pendingEvents is full), but CellList::build() recomputes cell
// membership from the stored positions, because only loadParticleState() (a file) sets the saved cells.
// A particle whose last event was a cell crossing sits on the face, and rounding puts it back in the old
// cell; its restored crossing event then moves it one cell behind where it is, so it gathers the wrong
// 27 cells for a whole traversal and misses collisions: overlaps of up to ~0.5 sigma within a few hundred
// collisions. Through a file (save, load) the cells are restored and continuation is exact.
BOOST_AUTO_TEST_CASE(export_events_then_new_scheduler_overlaps) {
    auto sys = test::lattice(5, 5, 5, 0.4, 1.0, 21);
    test::runAndExport(*sys, test::collisions(20000));
    BOOST_TEST(test::minimumGap(*sys) > -1e-10);
    for (int k = 0; k < 5; ++k) {
        test::runAndExport(*sys, test::collisions(300));
        BOOST_TEST(test::minimumGap(*sys) > -1e-10, "after piece " << k);
    }
}

BOOST_AUTO_TEST_SUITE_END()
