#pragma once
// Checks of a state's physics, independent of the neighbourhood plugin (a plain grid): used by
// `ricochet check`, `ricochet edit --density` and the tests.
#include "ricochet/system.hpp"

#include <string>
#include <vector>

namespace ricochet {

struct Overlap {
    std::uint32_t i = 0, j = 0;
    double depth = 0;  ///< contact distance minus separation (> 0)
};

/// Pairs closer than their contact distance by more than `tolerance` (in units of the pair's diameter), at
/// the local time `now`, nearest images. Expected O(N). At most `limit` are returned, deepest first.
std::vector<Overlap> findOverlaps(const System& system, double tolerance, std::size_t limit = 100);

/// Every physical problem of a loaded state, one line each (empty: none).
std::vector<std::string> checkState(const System& system, double overlapTolerance);

}  // namespace ricochet
