#pragma once
// Symmetric per-particle neighbour lists, shared by NeighbourList and ShearedNeighbourList. Particle i's
// neighbours are packed entries (Candidates::pack: id and image) in one array of rows of equal capacity, so
// that a list is handed to the interaction as it is. When one particle's list is made anew, its partners'
// lists are brought in line with it (updatePartners), touching only the pairs that changed.
//
// Writes may be watched: the functions that write an entry call onWrite(owner, image) after it (a list that
// must know, say, that it holds an image across a sliding boundary); the plain overloads watch nothing.
#include "ricochet/huge_pages.hpp"
#include "ricochet/plugin.hpp"
#include "../simd_support.hpp"

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace ricochet {

namespace pair_lists {
// The vector searches of PairLists, in pair_lists_avx2.cpp and pair_lists_avx512.cpp (compiled for their
// instruction sets by target attributes, which the declarations carry too: GCC takes a function declared with
// another target for a version of its own). The scalar references are the loops beside their calls.
#ifdef RICOCHET_AVX512
/// The first of the n entries of `row` whose id is j, or nullptr: 16 entries at a time.
RICOCHET_AVX512_TARGET std::uint32_t* findAvx512(std::uint32_t* row, std::uint32_t n, std::uint32_t j);
#endif
#ifdef RICOCHET_AVX2
/// Where id j is among the n ids (n if it is not), 8 compared at once; `ids` is padded to a multiple of 8
/// with an id no list holds.
RICOCHET_AVX2_TARGET std::uint32_t searchAvx2(const std::uint32_t* ids, std::uint32_t n, std::uint32_t j);
#endif
}  // namespace pair_lists

/// Time at which a point inside a bounding sphere of squared radius radius2, at displacement (dx, dy, dz) from
/// its centre at local time t and moving at (vx, vy, vz) relative to it, reaches the surface (the
/// cancellation-free root); +inf at rest; t if it is already out (only by rounding): it leaves now.
inline double sphereExitTime(double dx, double dy, double dz, double vx, double vy, double vz, double radius2,
                             double t) {
    const double v2 = (vx * vx + vy * vy) + vz * vz;
    if (v2 == 0) return INFINITY;
    const double q = (dx * vx + dy * vy) + dz * vz;
    const double room = radius2 - ((dx * dx + dy * dy) + dz * dz);
    if (room <= 0) return t;
#ifdef __SSE2__
    // The root of a sum that is never negative (room > 0): the instruction alone, without std::sqrt's test for
    // a negative operand (errno), which kept a call and a stack frame in nextEvent.
    const __m128d sum = _mm_set_sd(q * q + v2 * room);
    const double root = _mm_cvtsd_f64(_mm_sqrt_sd(sum, sum));
#else
    const double root = std::sqrt(q * q + v2 * room);
#endif
    // (root - q) / v2 or room / (q + root) by the sign of q, without a branch on it (a coin toss, mispredicted 1.2
    // times per collision): both quotients in one two-lane division, the one wanted kept by an SSE2 mask (GCC
    // turns a select of doubles back into a branch): ~8 instructions fewer than selecting the operands of one.
#ifdef __SSE2__
    const __m128d quotients = _mm_div_pd(_mm_setr_pd(root - q, room), _mm_setr_pd(v2, q + root));
    const __m128d inward = _mm_cmple_sd(_mm_set_sd(q), _mm_setzero_pd());
    const __m128d chosen =
        _mm_or_pd(_mm_and_pd(inward, quotients), _mm_andnot_pd(inward, _mm_unpackhi_pd(quotients, quotients)));
    return t + _mm_cvtsd_f64(chosen);
#else
    return t + (q <= 0 ? (root - q) / v2 : room / (q + root));
#endif
}

/// A prefetch the compiler cannot drop. GCC 12 at -O2 deleted whole loops of __builtin_prefetch (a prefetch is
/// not a side effect, so a loop of nothing but prefetches may go): prefetchCandidates compiled to a bare `ret`,
/// 30 % slower, in two hand-unrolled forms of the loop below. An `asm volatile` stays.
inline void prefetchLine(const void* address) {
#if defined(__x86_64__) && defined(__GNUC__)
    asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(address)));
#else
    __builtin_prefetch(address);
#endif
}

/// Prefetches the records of the n partners a list or row of packed entries names (they are about to be read).
/// Unrolled by 4: the loop's own counting and branching was a third of its instructions. (Tried and dropped:
/// steps of 4 on past the end, either to the stale words after a list, 0.98 side by side for lines
/// nobody reads, or repeating the last entry, which had 2 fewer mispredicted branches per collision but 100 more
/// instructions and gained nothing.) The address asked for is the record's start plus half the image code: an
/// entry is id * 128 + image, so entry / 2 is id * 64 + image / 2, a byte within the record's own line (images
/// are below 75), found by one shift instead of the two that take the id out and scale it.
inline void prefetchRecords(const std::uint32_t* entries, std::uint32_t n, const Particle* particles) {
    static_assert(sizeof(Particle) == 64 && alignof(Particle) == 64 && Candidates::kImageBits == 7 &&
                      ImageCode::pack(2, 1, 1) / 2 < 64,
                  "entry / 2 must lie within the line of its record");
    const char* base = reinterpret_cast<const char*>(particles);
#pragma GCC unroll 4
    for (std::uint32_t k = 0; k < n; ++k) prefetchLine(base + (entries[k] >> 1));
}

class PairLists {
public:
    /// Room added to every row when one fills up (O(N), rare), and left beyond the longest list by capacityFor.
    /// Small steps: rows are never more than a step longer than the longest list has been. (With 8, lists made
    /// at a load from a liquid's centres took 4 words more per particle than lists grown in a run, 309 against
    /// 292 B/particle at N = 10^6.)
    static constexpr std::uint32_t kSpare = 4;
    /// Growths that happen in place, in address space reserved up front (untouched until a growth writes it,
    /// so it costs no memory): a melting lattice's lists grow 5 times at N = 10^6.
    static constexpr std::uint32_t kReservedGrowths = 8;
    static std::uint32_t capacityFor(std::uint32_t longest) { return (longest + kSpare + 3) & ~3u; }

    /// `particles` empty lists in rows of `capacity` words each: the list's length, then room for capacity - 1
    /// entries. The length shares the list's first cache line: at N = 10^6 a separate array of lengths was one
    /// more miss per list read.
    void reset(std::size_t particles, std::uint32_t capacity) {
        capacity_ = std::max<std::uint32_t>(capacity, 2);
        particles_ = particles;
        // Room for kReservedGrowths growths is reserved: address space only, until a growth writes it (see grow).
        rows_.clear();
        rows_.reserve(particles * (capacity_ + kReservedGrowths * kSpare));
        rows_.assign(particles * capacity_, 0);
    }
    std::uint32_t capacity() const { return capacity_; }
    std::uint32_t length(std::uint32_t i) const { return row(i)[0]; }
    const std::uint32_t* list(std::uint32_t i) const { return row(i) + 1; }
    std::uint32_t* list(std::uint32_t i) { return rows_.data() + std::size_t(i) * capacity_ + 1; }

    static std::uint8_t mirrored(std::uint8_t image) {
        return ImageCode::pack(-ImageCode::nx(image), -ImageCode::ny(image), -ImageCode::nz(image));
    }

    template <class OnWrite>
    void append(std::uint32_t i, std::uint32_t j, std::uint8_t image, OnWrite&& onWrite) {
        if (full(i)) grow();
        list(i)[lengthOf(i)++] = Candidates::pack(j, image);
        onWrite(i, image);
    }
    void append(std::uint32_t i, std::uint32_t j, std::uint8_t image) { append(i, j, image, ignore); }
    /// Makes i's list the n packed `entries` (after startRebuild(i)), growing the rows if they are too short.
    void assign(std::uint32_t i, const std::uint32_t* entries, std::uint32_t n) {
        while (n + 1 > capacity_) grow();
        std::memcpy(list(i), entries, n * sizeof(std::uint32_t));
        lengthOf(i) = n;
    }

    /// Empties i's list before it is made anew, keeping the old one for updatePartners().
    void startRebuild(std::uint32_t i) {
        previous_.assign(list(i), list(i) + length(i));
        lengthOf(i) = 0;
    }

    /// After i's list was made anew (since startRebuild(i)), brings its partners' lists in line: most partners
    /// stay (a particle moves shell/2 between rebuilds), so only those that left or arrived, or whose image
    /// changed, are touched. Entry order within a list is irrelevant (a prediction is a minimum).
    template <class OnWrite>
    void updatePartners(std::uint32_t i, OnWrite&& onWrite) {
        const std::uint32_t n = length(i);
        matched_.assign(n, 0);
        const std::uint32_t* now = list(i);
#ifdef RICOCHET_AVX2
        if (vectorSearch_) prepareSearch(now, n);
#endif
        for (std::uint32_t old : previous_) {
            const std::uint32_t j = Candidates::idOf(old);
            std::uint32_t k = 0;
#ifdef RICOCHET_AVX2
            if (vectorSearch_) k = pair_lists::searchAvx2(ids_.data(), n, j);
            else
#endif
                while (k < n && Candidates::idOf(now[k]) != j) ++k;
            if (k == n) {
                remove(j, i);
                continue;
            }
            matched_[k] = 1;
            if (now[k] != old) replace(j, i, mirrored(Candidates::imageOf(now[k])), onWrite);
        }
        for (std::uint32_t k = 0; k < n; ++k) {
            if (matched_[k]) continue;
            const std::uint32_t e = list(i)[k];  // append() may move the lists
            append(Candidates::idOf(e), i, mirrored(Candidates::imageOf(e)), onWrite);
        }
    }
    void updatePartners(std::uint32_t i) { updatePartners(i, ignore); }

    /// Whether updatePartners searches the new list 8 ids at a time (AVX2, where the processor has it); the
    /// owner's `simd` parameter turns it off. Ids are unique in a list, so both find the same place.
    void searchWithVectors(bool on) { vectorSearch_ = on && processorSimdLevel() >= SimdLevel::Avx2; }

    /// Drops j from owner's list (if there), and gives j another image in it.
    void remove(std::uint32_t owner, std::uint32_t j) {
        if (std::uint32_t* e = find(owner, j)) *e = list(owner)[--lengthOf(owner)];
    }
    void replace(std::uint32_t owner, std::uint32_t j, std::uint8_t image) { replace(owner, j, image, ignore); }

private:
    static void ignore(std::uint32_t, std::uint8_t) {}

    std::uint32_t* find(std::uint32_t owner, std::uint32_t j) {
        std::uint32_t* row = list(owner);
#ifdef RICOCHET_AVX512
        if (processorHasAvx512()) return pair_lists::findAvx512(row, length(owner), j);
#endif
        for (std::uint32_t s = 0, n = length(owner); s < n; ++s)
            if (Candidates::idOf(row[s]) == j) return row + s;
        return nullptr;
    }
#ifdef RICOCHET_AVX2
    /// The ids of the n entries of a new list, for pair_lists::searchAvx2, and the rest of the last 8 an id no
    /// list holds.
    void prepareSearch(const std::uint32_t* entries, std::uint32_t n) {
        ids_.resize((n + 7) & ~7u);
        for (std::uint32_t k = 0; k < n; ++k) ids_[k] = Candidates::idOf(entries[k]);
        std::fill(ids_.begin() + n, ids_.end(), UINT32_MAX);
    }
#endif
    template <class OnWrite>
    void replace(std::uint32_t owner, std::uint32_t j, std::uint8_t image, OnWrite& onWrite) {
        if (std::uint32_t* e = find(owner, j)) {
            *e = Candidates::pack(j, image);
            onWrite(owner, image);
        }
    }
    /// A list is full: every list gets kSpare more places.
    void grow() {
        const std::uint32_t old = capacity_;
        capacity_ += kSpare;
        if (rows_.capacity() >= particles_ * capacity_) {
            // In place, last row first (each row moves up, never onto a row not yet moved): the memory peaks at
            // the new rows alone. A copy into a new array peaked at old + new, 373 B/particle at N = 10^6
            // when the lists of a melting lattice outgrew its rows. Words beyond a list's end are never read.
            rows_.resize(particles_ * capacity_);
            for (std::size_t i = particles_; i-- > 0;)
                std::memmove(&rows_[i * capacity_], &rows_[i * old], (1 + rows_[i * old]) * sizeof(std::uint32_t));
            return;
        }
        LargeVector<std::uint32_t> rows;
        rows.reserve(particles_ * (capacity_ + kReservedGrowths * kSpare));
        rows.resize(particles_ * capacity_);
        for (std::size_t i = 0; i < particles_; ++i)
            std::memcpy(&rows[i * capacity_], &rows_[i * old], (1 + rows_[i * old]) * sizeof(std::uint32_t));
        rows_.swap(rows);
    }

    const std::uint32_t* row(std::uint32_t i) const { return rows_.data() + std::size_t(i) * capacity_; }
    std::uint32_t& lengthOf(std::uint32_t i) { return rows_[std::size_t(i) * capacity_]; }
    bool full(std::uint32_t i) const { return length(i) + 1 == capacity_; }

    std::uint32_t capacity_ = 0;
    std::size_t particles_ = 0;
    LargeVector<std::uint32_t> rows_;      ///< in huge pages once large: read at random
    std::vector<std::uint32_t> previous_;  ///< the list before a rebuild
    std::vector<std::uint8_t> matched_;    ///< scratch of updatePartners()
    std::vector<std::uint32_t> ids_;       ///< scratch of updatePartners(): the new list's ids (prepareSearch)
    bool vectorSearch_ = false;
};

}  // namespace ricochet
