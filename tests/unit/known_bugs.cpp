// Reproducers of bugs found by the test suite, each disabled until it is fixed (run them with
// `unit_tests --run_test=known_bugs`). When a fix lands, enable the case (or move it into its topic's suite).
#include "ricochet/errors.hpp"
#include "ricochet/state_file.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <filesystem>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(known_bugs)

// CellList::saveParticleState() writes the built cell array, which is empty until build() runs (in the
// Scheduler constructor). A state with <Events> that is loaded and saved again without a Scheduler (a
// converter, a tool that edits a plugin, any library user) gets an empty <Cells> element, and the file it
// wrote can no longer be loaded: "<Neighbourhood><Cells>: expected N cell indices, read 0".
BOOST_AUTO_TEST_CASE(cell_list_state_lost_on_load_then_save, *boost::unit_test::disabled()) {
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

BOOST_AUTO_TEST_SUITE_END()
