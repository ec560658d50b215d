// NeighbourList's rebuild scan with AVX2: the places filter and the last pass. The scalar reference is
// NeighbourList::appendNearbyCentres in neighbour_list.cpp; both keep the same entries in the same order.
#include "neighbour_list_kernels.hpp"

#ifdef RICOCHET_AVX2
#include <cstring>

namespace ricochet::neighbour_list {

namespace {

/// Along one axis, the least distance max(|place + offset| - 1, 0) * unit (see passPlacesAvx2).
RICOCHET_AVX2_TARGET __m256 leastApartAvx2(__m256i place, __m256i offset, __m256 unit) {
    const __m256i apart = _mm256_abs_epi32(_mm256_add_epi32(place, offset));
    const __m256i least = _mm256_max_epi32(_mm256_sub_epi32(apart, _mm256_set1_epi32(1)), _mm256_setzero_si256());
    return _mm256_mul_ps(_mm256_cvtepi32_ps(least), unit);
}

/// Along one axis, the least distance max(|place + offset| - 1, 0) squared, in squared units.
RICOCHET_AVX2_TARGET __m256i leastApart2Avx2(__m256i place, __m256i offset) {
    const __m256i apart = _mm256_abs_epi32(_mm256_add_epi32(place, offset));
    const __m256i least = _mm256_max_epi32(_mm256_sub_epi32(apart, _mm256_set1_epi32(1)), _mm256_setzero_si256());
    return _mm256_mullo_epi32(least, least);
}

/// passPlacesAvx2 with kBits bits of place per axis and the ids above 3 * kBits (0: as `filter` says); with
/// kCube, the sums of whole squared units are compared with filter.cubeLimit2, 6 vector operations fewer
/// per 8 centres than in floats (a centre within the cutoff passes either way: the last pass decides).
template <int kBits, bool kCube>
RICOCHET_AVX2_TARGET std::uint32_t passPlaces(const std::uint32_t* const* blocks, const CellPlaces& places, int cells,
                                              const PlaceFilter& filter, std::uint32_t* entries) {
    // For each 8-bit mask, the lanes of its set bits in order (the rest 0): a left-pack by vpermd.
    alignas(16) static constexpr auto kLeftPack8 = [] {
        struct Table {
            std::uint8_t lanes[256][8];
        } t{};
        for (int m = 0; m < 256; ++m)
            for (int lane = 0, out = 0; lane < 8; ++lane)
                if (m & (1 << lane)) t.lanes[m][out++] = std::uint8_t(lane);
        return t;
    }();
    const int bits = kBits ? kBits : filter.bits, tagBits = kBits ? 3 * kBits : filter.tagBits;
    const __m256i mask = _mm256_set1_epi32((1 << bits) - 1);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256 ux = _mm256_set1_ps(filter.unit[0]), uy = _mm256_set1_ps(filter.unit[1]),
                 uz = _mm256_set1_ps(filter.unit[2]);
    const __m256 limit = _mm256_set1_ps(filter.limit2);
    const __m256i cubeLimit = _mm256_set1_epi32(filter.cubeLimit2 + 1);  // "least2 <= cubeLimit2"
    std::uint32_t found = 0;
    for (int c = 0; c < cells; ++c) {
        const std::uint32_t* block = blocks[c];
        const int count = int(block[0]);
        const __m256i ox = _mm256_set1_epi32(places.cell[c].x), oy = _mm256_set1_epi32(places.cell[c].y);
        const __m256i oz = _mm256_set1_epi32(places.cell[c].z), image = _mm256_set1_epi32(places.cell[c].image);
        for (int g = 0; g < count; g += 8) {  // reads at most kReadAhead words past the block, which the grid allows
            const __m256i words = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(block + 1 + g));
            const __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(count - g), lane);
            const __m256i px = _mm256_and_si256(_mm256_srli_epi32(words, 2 * bits), mask);
            const __m256i py = _mm256_and_si256(_mm256_srli_epi32(words, bits), mask),
                          pz = _mm256_and_si256(words, mask);
            __m256i pass;
            if constexpr (kCube) {
                const __m256i least2 = _mm256_add_epi32(
                    _mm256_add_epi32(leastApart2Avx2(px, ox), leastApart2Avx2(py, oy)), leastApart2Avx2(pz, oz));
                pass = _mm256_and_si256(_mm256_cmpgt_epi32(cubeLimit, least2), live);
            } else {
                const __m256 ex = leastApartAvx2(px, ox, ux), ey = leastApartAvx2(py, oy, uy),
                             ez = leastApartAvx2(pz, oz, uz);
                const __m256 least2 =
                    _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey)), _mm256_mul_ps(ez, ez));
                pass = _mm256_and_si256(_mm256_castps_si256(_mm256_cmp_ps(least2, limit, _CMP_LT_OQ)), live);
            }
            const unsigned keep = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(pass)));
            const __m256i packed =
                _mm256_or_si256(_mm256_slli_epi32(_mm256_srli_epi32(words, tagBits), Candidates::kImageBits), image);
            const __m256i control =
                _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kLeftPack8.lanes[keep])));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(entries + found),
                                _mm256_permutevar8x32_epi32(packed, control));
            found += unsigned(__builtin_popcount(keep));
        }
    }
    return found;
}

}  // namespace

/// The middle pass of NeighbourList::appendNearbyCentres with places (filter.bits of them per axis): the
/// entries of the centres in the `cells` blocks that may be within the cutoff by their places in their cells,
/// 8 words at a time, without reading a centre. Per axis, the places of i and j, a = (j's cell offset) * 2^b +
/// q_j - q_i units apart, put j's centre at least max(|a| - 1, 0) units from i's (each place is the floor of
/// the position in units); the least distance those give is compared with the cutoff (in floats, against a
/// cutoff a hair larger, filter.limit2: every pair within the cutoff passes). Of the ~75 centres of a rebuild's cells
/// ~19 pass, ~14 of them within the cutoff; only theirs are read then, by the last pass, which decides exactly as
/// without places. Returns how many were written to `entries`, in the order of the scalar pass.
RICOCHET_AVX2_TARGET std::uint32_t passPlacesAvx2(const std::uint32_t* const* blocks, const CellPlaces& places,
                                                  int cells, const PlaceFilter& filter, std::uint32_t* entries) {
    // The widths of places that occur (2 to 4 bits, the ids in the words' other bits) get shifts by constants:
    // counts in registers are spilled, and reloaded at every step (~10 instructions per collision).
    const bool cube = filter.cubeLimit2 > 0;
    const bool usual = filter.tagBits == 3 * filter.bits;
    if (usual && filter.bits == 4)
        return (cube ? passPlaces<4, true> : passPlaces<4, false>)(blocks, places, cells, filter, entries);
    if (usual && filter.bits == 3)
        return (cube ? passPlaces<3, true> : passPlaces<3, false>)(blocks, places, cells, filter, entries);
    if (usual && filter.bits == 2)
        return (cube ? passPlaces<2, true> : passPlaces<2, false>)(blocks, places, cells, filter, entries);
    return (cube ? passPlaces<0, true> : passPlaces<0, false>)(blocks, places, cells, filter, entries);
}

/// The last pass of NeighbourList::appendNearbyCentres, 4 centres at a time in one run over all the cells (the scalar
/// pass's loop per cell ended unpredictably after 0-8 centres: 20 mispredicted branches per rebuild): the
/// same differences, image shifts (subtracting +0 where the scalar pass subtracts nothing) and sums, so the
/// same entries are kept, in the same order, into `kept`. Returns how many.
RICOCHET_AVX2_TARGET std::uint32_t keepWithinCutoffAvx2(std::uint32_t i, const Centres& centres, std::uint32_t* entries,
                                                        std::uint32_t found, std::uint32_t* kept) {
    // Left-packing controls: for each 4-bit mask, the bytes of the kept 32-bit lanes moved to the front.
    alignas(16) static constexpr auto kLeftPack = [] {
        struct Table {
            std::uint8_t bytes[16][16];
        } t{};
        for (int m = 0; m < 16; ++m) {
            int out = 0;
            for (int lane = 0; lane < 4; ++lane)
                if (m & (1 << lane)) {
                    for (int b = 0; b < 4; ++b) t.bytes[m][4 * out + b] = std::uint8_t(4 * lane + b);
                    ++out;
                }
            for (int b = 4 * out; b < 16; ++b) t.bytes[m][b] = 0x80;
        }
        return t;
    }();
    const Vec3& ci = centres.ci;
    const Vec3& L = centres.L;
    const double* base = centres.base;
    const std::uint32_t padding = Candidates::pack(i, ImageCode::kPrimary);  // i itself: never kept
    for (std::uint32_t s = 0; s < 4; ++s) entries[found + s] = padding;
    const __m256d cx = _mm256_set1_pd(ci.x()), cy = _mm256_set1_pd(ci.y()), cz = _mm256_set1_pd(ci.z());
    const __m256d Lx = _mm256_set1_pd(L.x()), Ly = _mm256_set1_pd(L.y()), Lz = _mm256_set1_pd(L.z());
    const __m256d cutoff2 = _mm256_set1_pd(centres.cutoff2);
    const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
    const __m128i self = _mm_set1_epi32(int(i)), imageMask = _mm_set1_epi32(int(Candidates::kImageMask)),
                  primary = _mm_set1_epi32(ImageCode::kPrimary);
    std::uint32_t listed = 0;
    for (std::uint32_t s = 0; s < found; s += 4) {
        const __m128i packed = _mm_loadu_si128(reinterpret_cast<const __m128i*>(entries + s));
        const __m128i ids = _mm_srli_epi32(packed, Candidates::kImageBits);
        const double* a = base + 4 * std::size_t(std::uint32_t(_mm_cvtsi128_si32(ids)));
        const double* b = base + 4 * std::size_t(std::uint32_t(_mm_extract_epi32(ids, 1)));
        const double* e = base + 4 * std::size_t(std::uint32_t(_mm_extract_epi32(ids, 2)));
        const double* f = base + 4 * std::size_t(std::uint32_t(_mm_extract_epi32(ids, 3)));
        // (x y z -) of the 4 centres, transposed into one vector per axis (a masked load reads nothing past a
        // centre, so none past the array's end).
        const __m256d ra = _mm256_maskload_pd(a, xyz), rb = _mm256_maskload_pd(b, xyz);
        const __m256d re = _mm256_maskload_pd(e, xyz), rf = _mm256_maskload_pd(f, xyz);
        const __m256d lo0 = _mm256_unpacklo_pd(ra, rb), hi0 = _mm256_unpackhi_pd(ra, rb);
        const __m256d lo1 = _mm256_unpacklo_pd(re, rf), hi1 = _mm256_unpackhi_pd(re, rf);
        __m256d ex = _mm256_sub_pd(cx, _mm256_permute2f128_pd(lo0, lo1, 0x20));
        __m256d ey = _mm256_sub_pd(cy, _mm256_permute2f128_pd(hi0, hi1, 0x20));
        __m256d ez = _mm256_sub_pd(cz, _mm256_permute2f128_pd(lo0, lo1, 0x31));
        const __m128i codes = _mm_and_si128(packed, imageMask);
        if (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(codes, primary))) != 0xF) {
            alignas(16) std::uint32_t image[4];
            _mm_store_si128(reinterpret_cast<__m128i*>(image), codes);
            const ImageShifts& n = kImageShifts;
            ex = _mm256_sub_pd(
                ex, _mm256_mul_pd(_mm256_setr_pd(n.nx[image[0]], n.nx[image[1]], n.nx[image[2]], n.nx[image[3]]), Lx));
            ey = _mm256_sub_pd(
                ey, _mm256_mul_pd(_mm256_setr_pd(n.ny[image[0]], n.ny[image[1]], n.ny[image[2]], n.ny[image[3]]), Ly));
            ez = _mm256_sub_pd(
                ez, _mm256_mul_pd(_mm256_setr_pd(n.nz[image[0]], n.nz[image[1]], n.nz[image[2]], n.nz[image[3]]), Lz));
        }
        const __m256d r2 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)), _mm256_mul_pd(ez, ez));
        const unsigned within = unsigned(_mm256_movemask_pd(_mm256_cmp_pd(r2, cutoff2, _CMP_LT_OQ)));
        const unsigned other = ~unsigned(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(ids, self))));
        const unsigned keep = within & other & 15u;
        const __m128i control = _mm_load_si128(reinterpret_cast<const __m128i*>(kLeftPack.bytes[keep]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(kept + listed), _mm_shuffle_epi8(packed, control));
        listed += unsigned(__builtin_popcount(keep));
    }
    return listed;
}

}  // namespace ricochet::neighbour_list
#endif
