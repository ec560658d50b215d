#pragma once
// The vector kernels of NeighbourList's rebuild scan, each in a file of its own (neighbour_list_avx2.cpp,
// neighbour_list_avx512.cpp), compiled for its instruction set by a target attribute and chosen at run time
// (NeighbourList::appendNearbyCentres and visitCell, simd_support.hpp). The scalar reference is in
// neighbour_list.cpp: each kernel computes the same distances in the same order, so all make the same lists.
#include "pair_lists.hpp"
#include "ricochet/plugin.hpp"
#include "../simd_support.hpp"

#include <cstdint>

namespace ricochet::neighbour_list {

/// What passPlacesAvx2 needs of the cells a rebuild scans: per cell, its offset along each axis in units of
/// places less i's place, and its image code (one 16-byte record, written at once).
struct CellPlaces {
    struct alignas(16) Cell {
        std::int32_t x, y, z, image;
    };
    Cell cell[27];
};

/// The places of the grid's words: bits per axis, the unit along each axis, the squared cutoff a hair larger
/// (all in floats), and where the id starts in a word. Where the unit is the same along all three axes,
/// cubeLimit2 is the squared cutoff a hair larger in squared units, rounded down (0 otherwise): the least
/// distances are then compared as whole numbers.
struct PlaceFilter {
    int bits;
    float unit[3];
    float limit2;
    int tagBits;
    std::int32_t cubeLimit2;
};

/// The centres a scan compares with particle i's: x y z and a fourth double each, from `base`; i's centre
/// ci, the box and the squared cutoff.
struct Centres {
    const double* base;
    const Vec3& ci;
    const Vec3& L;
    double cutoff2;
};

// The attribute is on the declarations too: GCC takes a function declared with another target for a version
// of its own (function multiversioning).
#ifdef RICOCHET_AVX2
/// The entries (id and image) of the centres in the `cells` blocks that may be within the cutoff by their
/// places, in the order of the scalar pass; returns how many were written to `entries`.
RICOCHET_AVX2_TARGET std::uint32_t passPlacesAvx2(const std::uint32_t* const* blocks, const CellPlaces& places,
                                                  int cells, const PlaceFilter& filter, std::uint32_t* entries);
/// Of the `found` entries, those within the cutoff of i's centre (i itself left out), into `kept`, in
/// order; returns how many. Writes 4 entries past `found` in `entries` (padding).
RICOCHET_AVX2_TARGET std::uint32_t keepWithinCutoffAvx2(std::uint32_t i, const Centres& centres, std::uint32_t* entries,
                                                        std::uint32_t found, std::uint32_t* kept);
#endif
#ifdef RICOCHET_AVX512
/// Appends to i's list in `lists` every centre of `block` (a grid cell's block, ids shifted by tagBits) whose
/// image (nx, ny, nz) is within the cutoff of i's centre.
RICOCHET_AVX512_TARGET void appendWithinAvx512(PairLists& lists, std::uint32_t i, const std::uint32_t* block,
                                               int tagBits, const Centres& centres, int nx, int ny, int nz);
#endif

}  // namespace ricochet::neighbour_list
