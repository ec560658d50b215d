#pragma once
// A grid of cells over the box, shared by the CellList and NeighbourList neighbourhoods. Each cell is a block
// [count, word, word, ...] of one capacity for all (doubled for all when one fills up: rare, O(cells)), so a
// scan reads contiguous memory; slot_ is each particle's place in its block. A word is a particle's id, or,
// with tags (useTags), the id shifted up with a few bits of the owner's beside it (NeighbourList: where in
// the cell the centre lies, so that a scan can pass over most centres without reading them). The order
// inside a block is irrelevant to the results (predictions are minima over a total order), so only the cell
// of each particle needs saving.
#include "ricochet/errors.hpp"
#include "ricochet/huge_pages.hpp"
#include "ricochet/particle.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace ricochet {

class CellGrid {
public:
    /// Cells of at least `reach` (a hair more, for rounding) along each side of a box of sides L, for a list
    /// whose centres see the 27 cells around their own: at least 3 per side, or `who` says why not.
    static void cellsOfReach(const Vec3& L, double reach, const std::string& who, int n[3]) {
        for (int a = 0; a < 3; ++a) {
            const double count = std::floor(L[a] / (reach * (1 + 1e-9)));
            refuseTooMany(count, L, a, reach, who);
            n[a] = int(count);
            if (n[a] < 3)
                throw InputError(who + ": the box is too small: L_" + std::string(1, "xyz"[a]) + " = " +
                                 formatDouble(L[a]) + " holds " + std::to_string(n[a]) +
                                 " cells of sigma_max + shell = " + formatDouble(reach) +
                                 " (at least 3 are needed); use more particles or a smaller shell");
        }
        refuseTooMany(double(n[0]) * n[1] * n[2], L, -1, reach, who);
    }
    /// Cells along one axis (or, axis -1, in all) that an int, and the memory, can hold.
    static constexpr double kMaxCellsPerAxis = 1 << 20, kMaxCells = double(1u << 31);
    /// Refuses `count` cells of `width` along axis `axis` of L (-1: the whole grid) if there are more than a grid
    /// can have: a box of 10^300 would overflow the count.
    static void refuseTooMany(double count, const Vec3& L, int axis, double width, const std::string& who) {
        const double most = axis < 0 ? kMaxCells : kMaxCellsPerAxis;
        if (count <= most) return;
        const std::string where =
            axis < 0 ? "the box " + formatDouble(L[0]) + " x " + formatDouble(L[1]) + " x " + formatDouble(L[2])
                     : "L_" + std::string(1, "xyz"[axis]) + " = " + formatDouble(L[axis]);
        throw InputError(who + ": " + where + " holds " + formatDouble(count) + " cells of width " +
                         formatDouble(width) + " (at most " + formatDouble(most) +
                         "): the box is far too large for its particles");
    }
    /// How far position r lies outside cell c (0 inside), along the axis where it lies farthest; `axis` says which.
    double distanceOutside(std::uint32_t c, const Vec3& r, const Vec3& L, int& axis) const {
        int k[3];
        coords(c, k);
        double worst = 0;
        axis = 0;
        for (int a = 0; a < 3; ++a) {
            const double lo = k[a] * width_[a], hi = k[a] + 1 == n_[a] ? L[a] : (k[a] + 1) * width_[a];
            const double d = std::max(lo - r[a], r[a] - hi);
            if (d > worst) worst = d, axis = a;
        }
        return worst;
    }
    /// n[a] cells along each axis of a box of sides L.
    void setUp(const int n[3], const Vec3& L) {
        for (int a = 0; a < 3; ++a) n_[a] = n[a], width_[a] = L[a] / n[a];
    }
    int cells(int axis) const { return n_[axis]; }
    double width(int axis) const { return width_[axis]; }
    std::size_t size() const { return std::size_t(n_[0]) * n_[1] * n_[2]; }

    int index(int x, int y, int z) const { return x + n_[0] * (y + n_[1] * z); }
    void coords(std::uint32_t c, int k[3]) const {
        k[0] = int(c % std::uint32_t(n_[0]));
        c /= std::uint32_t(n_[0]);
        k[1] = int(c % std::uint32_t(n_[1]));
        k[2] = int(c / std::uint32_t(n_[1]));
    }
    /// Row (y index) of cell c.
    int row(std::uint32_t c) const { return int((c / std::uint32_t(n_[0])) % std::uint32_t(n_[1])); }
    /// Cell of a position (clamped: a point a rounding error outside the box belongs to the face cell).
    std::uint32_t cellOfPosition(const Vec3& r) const {
        int k[3];
        coordsOfPosition(r, k);
        return std::uint32_t(index(k[0], k[1], k[2]));
    }
    /// The same cell's coordinates.
    void coordsOfPosition(const Vec3& r, int k[3]) const {
        for (int a = 0; a < 3; ++a) k[a] = floorWithin(r[a] / width_[a], n_[a] - 1);
    }
    /// The floor of x clamped to [0, top] (0 for NaN). Clamped first, the truncation of the conversion is the
    /// floor: std::floor, without SSE4.1, takes ~10 instructions.
    static int floorWithin(double x, int top) {
        const double most = double(top);
        return int(x > 0.0 ? (x < most ? x : most) : 0.0);
    }
    /// Calls visit(y, z, ny, nz, centre) for the 9 rows along x around cell coordinates k: y and z folded into
    /// the grid, ny and nz the periodic images they came from, `centre` for k's own row.
    template <class Visit>
    void forEachRowAround(const int k[3], Visit&& visit) const {
        for (int dz = -1; dz <= 1; ++dz) {
            int z = k[2] + dz, nz = 0;
            wrapIndex(z, nz, n_[2]);
            for (int dy = -1; dy <= 1; ++dy) {
                int y = k[1] + dy, ny = 0;
                wrapIndex(y, ny, n_[1]);
                visit(y, z, ny, nz, dy == 0 && dz == 0);
            }
        }
    }
    /// Folds a neighbouring index k back into [0, n), noting the periodic image it came from.
    static void wrapIndex(int& k, int& image, int n) {
        if (k < 0) k += n, image = -1;
        else if (k >= n) k -= n, image = 1;
    }

    /// Words are id << bits | tag from now on (before fill; 0 bits: the id alone, the default).
    void useTags(int bits) { tagBits_ = bits; }
    int tagBits() const { return tagBits_; }
    std::uint32_t idOf(std::uint32_t word) const { return word >> tagBits_; }

    /// Places every particle: particle i in cell cellOfParticle[i], with tags[i] beside it (none: 0).
    void fill(const std::vector<std::uint32_t>& cellOfParticle, const std::vector<std::uint32_t>& tags = {}) {
        cell_ = cellOfParticle;
        std::vector<std::uint32_t> count(size(), 0);
        std::uint32_t fullest = 0;
        for (std::uint32_t c : cell_) fullest = std::max(fullest, ++count[c]);
        std::vector<std::uint32_t> words(cell_.size());
        for (std::uint32_t i = 0; i < cell_.size(); ++i) words[i] = wordOf(i, tags.empty() ? 0 : tags[i]);
        layout(std::max<std::uint32_t>(7, (fullest + 1) | 3u), words);  // count + words: a multiple of 4
    }
    std::uint32_t cellOf(std::uint32_t i) const { return cell_[i]; }
    const std::vector<std::uint32_t>& membership() const { return cell_; }
    /// Block of cell c: block[0] members, their words in block[1 .. block[0]].
    const std::uint32_t* block(std::size_t c) const { return cells_.data() + c * stride_; }
    /// Words a block holds; any block may be read kReadAhead words past its end (the last one too).
    std::uint32_t capacity() const { return stride_ - 1; }
    static constexpr std::uint32_t kReadAhead = 8;
    /// Place of particle i in its cell's block: idOf(block[slot(i)]) == i.
    std::uint32_t slot(std::uint32_t i) const { return slot_[i]; }

    /// Particle i is now in cell c, with `tag` beside it.
    void move(std::uint32_t i, std::uint32_t c, std::uint32_t tag = 0) {
        if (c == cell_[i]) {
            if (tagBits_) cells_[std::size_t(c) * stride_ + slot_[i]] = wordOf(i, tag);  // without tags nothing changes
            return;
        }
        remove(i);
        insert(i, c, wordOf(i, tag));
    }

private:
    std::uint32_t wordOf(std::uint32_t i, std::uint32_t tag) const { return (i << tagBits_) | tag; }
    /// Blocks of `capacity` words, particle i's word words[i].
    void layout(std::uint32_t capacity, const std::vector<std::uint32_t>& words) {
        stride_ = capacity + 1;
        cells_.assign(size() * stride_ + kReadAhead, 0);
        slot_.assign(cell_.size(), 0);
        for (std::uint32_t i = 0; i < cell_.size(); ++i) insert(i, cell_[i], words[i]);
    }
    void insert(std::uint32_t i, std::uint32_t c, std::uint32_t word) {
        cell_[i] = c;
        std::uint32_t* b = cells_.data() + std::size_t(c) * stride_;
        if (b[0] + 1 == stride_) {
            // Full: double every cell's capacity, re-inserting every particle's word (i's too).
            std::vector<std::uint32_t> words(cell_.size());
            for (std::uint32_t k = 0; k < cell_.size(); ++k)
                if (k != i) words[k] = cells_[std::size_t(cell_[k]) * stride_ + slot_[k]];
            words[i] = word;
            layout(2 * (stride_ - 1), words);
            return;
        }
        slot_[i] = ++b[0];
        b[b[0]] = word;
    }
    void remove(std::uint32_t i) {
        std::uint32_t* b = cells_.data() + std::size_t(cell_[i]) * stride_;
        const std::uint32_t last = b[b[0]--];
        b[slot_[i]] = last;
        slot_[idOf(last)] = slot_[i];
    }

    int n_[3] = {0, 0, 0};
    double width_[3] = {1, 1, 1};
    int tagBits_ = 0;
    std::uint32_t stride_ = 1;
    LargeVector<std::uint32_t> cells_, slot_;  ///< in huge pages once large (ricochet/huge_pages.hpp): read at random
    std::vector<std::uint32_t> cell_;          ///< a plain vector: membership() hands it out as one
};

}  // namespace ricochet
