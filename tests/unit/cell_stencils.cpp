// CellList with `stencils`: every cell keeps the candidates of the cells around it, updated as particles cross
// and as the sliding strips move on. The rows must always hold exactly what a gather from the cells would
// copy (plus the particle itself), so the trajectory is the same to the last bit as without them, in
// periodic and sheared boxes, with 3 cells along an axis (where a crossing changes the images of cells that
// stay in the stencil), while the offset wraps and the clock is rebased.
#include "ricochet/generate/lattice.hpp"
#include "ricochet/internal/scheduler.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

using namespace ricochet;

namespace {

/// N = 432 in a 4:1:1 box (12 x 3 x 3 FCC cells), n = 0.9, alpha = 0.7.
std::unique_ptr<System> box(double shearRate, const std::string& neighbourhood) {
    LatticeSpec spec;
    spec.cells = {12, 3, 3};
    spec.density = 0.9;
    spec.alpha = 0.7;
    spec.shearRate = shearRate;
    spec.seed = 11;
    spec.neighbourhood = neighbourhood;
    return makeLatticeState(spec);
}

/// The candidates of particle i, as sorted packed entries, without i itself.
std::vector<std::uint32_t> candidatesOf(const System& sys, std::uint32_t i) {
    Candidates c;
    sys.neighbourhood->gather(i, sys.now, c);
    std::vector<std::uint32_t> entries;
    if (c.packed) entries.assign(c.packed, c.packed + c.packedCount);
    for (std::size_t k = 0; k < c.ids.size(); ++k) entries.push_back(Candidates::pack(c.ids[k], c.images[k]));
    const std::uint32_t self = Candidates::pack(i, ImageCode::kPrimary);
    const auto selves = std::count(entries.begin(), entries.end(), self);
    BOOST_TEST(selves <= 1);
    entries.erase(std::remove(entries.begin(), entries.end(), self), entries.end());
    std::sort(entries.begin(), entries.end());
    return entries;
}

bool sameBits(const System& a, const System& b) {
    if (a.size() != b.size() || std::memcmp(&a.now, &b.now, sizeof(double)) != 0) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(a.particles[i].r.data(), b.particles[i].r.data(), 3 * sizeof(double)) != 0 ||
            std::memcmp(a.particles[i].v.data(), b.particles[i].v.data(), 3 * sizeof(double)) != 0)
            return false;
    return true;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(cell_stencils)

BOOST_AUTO_TEST_CASE(rows_hold_what_the_cells_hold_and_the_trajectory_is_the_same) {
    // min_cell_width 1.6 leaves 3 cells along y and z (L = 4.9), the smallest grid allowed.
    for (double shearRate : {0.0, 1.0})
        for (const std::string width : {"0", "1.6"}) {
            BOOST_TEST_CONTEXT("shear rate " << shearRate << ", min_cell_width " << width) {
                auto plain = box(shearRate, "CellList:min_cell_width=" + width);
                auto rows = box(shearRate, "CellList:stencils=true,min_cell_width=" + width);
                Scheduler a(*plain), b(*rows);
                // 40 chunks of 5000 collisions: about 460 per particle, so every particle crosses many times; in
                // the sheared box the strain reaches ~ 60, so the offset (sliding 4.9 per unit time over
                // L_x = 19.7) wraps about 15 times, and the clock is rebased (every 64 N = 27 648 events).
                for (int chunk = 0; chunk < 40; ++chunk) {
                    a.run(test::collisions(5000));
                    b.run(test::collisions(5000));
                    BOOST_REQUIRE(sameBits(*plain, *rows));
                    if (chunk % 8 != 7) continue;
                    std::size_t differing = 0;
                    for (std::uint32_t i = 0; i < rows->size(); ++i)
                        differing += candidatesOf(*plain, i) != candidatesOf(*rows, i);
                    BOOST_TEST(differing == 0u,
                               differing << " particles whose row differs from their cells after chunk " << chunk);
                }
                BOOST_TEST_MESSAGE("strain " << rows->simTime() * shearRate << ", " << rows->collisions
                                             << " collisions");
                if (shearRate > 0) BOOST_TEST(rows->simTime() * shearRate > 20.0);  // the offset wrapped several times
            }
        }
}

BOOST_AUTO_TEST_CASE(a_saved_state_continues_exactly) {
    // Rows are not saved: they are made again from the saved cells. Row order differs after a reload, which
    // must not matter.
    const std::string dir = test::temporaryDirectory("cell_stencils");
    auto make = [] { return box(1.0, "CellList:stencils=true"); };
    const std::string whole = test::runInPieces(dir, make, {30000}, "whole");
    const std::string pieces = test::runInPieces(dir, make, {10000, 7000, 13000}, "pieces");
    BOOST_TEST(whole == pieces, test::firstDifference(whole, pieces));
}

BOOST_AUTO_TEST_CASE(init_picks_stencils_where_they_were_measured_fastest) {
    // doc/performance.md, "Neighbourhoods, and how init chooses one": stencils under shear from n = 0.6, in
    // periodic boxes at 0.35 <= n < 0.75 (0.7 from N = 32 000 on, 0.6 from 10^6 on); plain cells below,
    // neighbour lists above where the box holds 3 list cells per side.
    const Vec3 big(20, 20, 20), small(4, 4, 4), huge(120, 120, 120);
    BOOST_TEST(chooseNeighbourhood(0.3, 0, big, 1) == "CellList");
    BOOST_TEST(chooseNeighbourhood(0.5, 0, big, 1) == "CellList:stencils=true");
    BOOST_TEST(chooseNeighbourhood(0.7, 0, big, 1) == "CellList:stencils=true");  // N = 5 600
    BOOST_TEST(chooseNeighbourhood(0.7, 0, 2 * big, 1) == "NeighbourList");       // N = 44 800
    BOOST_TEST(chooseNeighbourhood(0.65, 0, 2 * big, 1) == "CellList:stencils=true");
    BOOST_TEST(chooseNeighbourhood(0.6, 0, huge, 1) == "NeighbourList");  // N = 1 036 800
    BOOST_TEST(chooseNeighbourhood(0.55, 0, huge, 1) == "CellList:stencils=true");
    BOOST_TEST(chooseNeighbourhood(0.86, 0, big, 1) == "NeighbourList");
    BOOST_TEST(chooseNeighbourhood(0.86, 0, small, 1) == "CellList:stencils=true");  // no room for 3 list cells
    BOOST_TEST(chooseNeighbourhood(0.5, 1, big, 1) == "CellList");
    BOOST_TEST(chooseNeighbourhood(0.9, 1, big, 1) == "CellList:stencils=true");
}

BOOST_AUTO_TEST_SUITE_END()
