// Neighbourhood "NeighbourList": each particle carries a bounding sphere of radius shell/2 around a fixed
// centre, and a list of neighbours: the particles whose centres lie within sigma_max + shell of its own.
// Two particles in contact are necessarily in each other's lists, so a prediction needs only the list
// (about half the candidates of 27 cells at liquid densities). Leaving the bounding sphere, or the box, is
// an event of the particle ("rebuild"): it is re-centred, wrapped into the box, and its list is made anew from
// a coarse grid of centres; its old and new neighbours' lists are updated with it, so lists stay symmetric.
// The grid keeps, beside each id, where in its cell the centre lies (a few bits per axis), so that the AVX2
// scan of a rebuild reads only the centres that may be within reach (passPlacesAvx2).
//
// Sliding (Lees-Edwards) images move relative to the centres. A particle in the top or bottom row of the grid
// lists the images across the y boundary that come within reach while the offset moves through a window of
// windowCells_ grid cells, and rebuilds when the offset leaves that window (as CellList's strip refresh).
//
// Exact continuation: a pair is in the lists if the criterion holds as seen by the one of the two that was
// rebuilt last (inside the box the criterion is symmetric to the last bit). Each particle's centre, the
// sequence number of its last rebuild and its offset window are saved, and the lists are made from them.
#include "cell_grid.hpp"
#include "neighbour_list_kernels.hpp"
#include "pair_lists.hpp"
#include "../simd_support.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/row_text.hpp"
#include "ricochet/system.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <sstream>
#include <type_traits>

namespace ricochet {

class NeighbourList : public Neighbourhood {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Neighbourhood", "NeighbourList",
                         "Neighbour lists with a shell; leaving one's shell, the box or (sheared) one's offset window "
                         "is a particle event. Fastest for dense periodic systems (n sigma^3 >= 0.75; from 0.7 at N >= "
                         "32 000, 0.6 at 10^6).")
                .real("shell", "0.6", "sigma",
                      "skin added to sigma_max: particles whose centres are within sigma_max + shell are neighbours",
                      1e-6, 10)
                .integer("window", "2",
                         "sheared boxes: cells of sigma_max + shell that the offset may move before a particle next to "
                         "the sliding boundary rebuilds its list (wider: fewer rebuilds, longer lists there)",
                         2, 64)
                .boolean("simd", "true",
                         "when a list is rebuilt, scan centres 8 at a time with AVX-512 or 4 with AVX2, and search the "
                         "new list 8 ids at a time, where the processor has it (false: one at a time); all make the "
                         "same lists");
        return schema;
    }

    NeighbourList(const Config& config, System& system)
        : sys_(system),
          shell_(config.real("shell")),
          windowCells_(int(config.integer("window"))),
          simd_(config.boolean("simd")),
          simdLevel_(simdLevel(simd_)) {
        lists_.searchWithVectors(simdLevel_ >= SimdLevel::Avx2);
    }

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("shell", shell_).set("window", (long long)windowCells_).set("simd", simd_);
    }

    void build() override {
        if (sys_.size() > kMaxParticles)
            throw InputError("NeighbourList: at most " + std::to_string(kMaxParticles) + " particles (this state has " +
                             std::to_string(sys_.size()) + "); use Neighbourhood CellList");
        sliding_ = sys_.boundary->slidingVelocity() != 0;
        if (sys_.boundary->slidingVelocity() < 0)
            throw InputError("NeighbourList: a negative sliding velocity is not supported; use Neighbourhood CellList");
        const double cutoff = sys_.interaction->range() + shell_;
        cutoff2_ = cutoff * cutoff;
        // A hair inside shell/2, so that rounding in the exit time can never take a particle past it.
        exitRadius2_ = std::pow(0.5 * shell_ * (1 - 1e-9), 2);
        setUpGrid(cutoff);
        placeCentres();
        buildAllLists();
    }

    void gather(std::uint32_t i, double now, Candidates& out) const override {
        if (sliding_ && inBoundaryRow(i)) return gatherAcrossSliding(i, now, out);
        // The list is handed over as it is. Its partners' records were asked for already: by the scheduler's
        // look-ahead (prefetchCandidates) or, for a list just made, by execute. Asking again here cost 5 % of
        // the instructions of a collision for lines already on their way.
        out.view(lists_.list(i), lists_.length(i));
    }

    void prefetch(std::uint32_t i) const override {
        __builtin_prefetch(lists_.list(i));
        __builtin_prefetch(lists_.list(i) + 16);  // a list's second cache line: ~15 entries, rows not line-aligned
        __builtin_prefetch(&centre_[i].r);
    }

    void prefetchCandidates(std::uint32_t i) const override {
        prefetchRecords(lists_.list(i), lists_.length(i), sys_.particles.data());
    }
    std::uint32_t prefetchSomeCandidates(std::uint32_t i, std::uint32_t from, std::uint32_t count) const override {
        const std::uint32_t n = lists_.length(i);
        if (from < n) prefetchRecords(lists_.list(i) + from, std::min(count, n - from), sys_.particles.data());
        return n;
    }

    double nextEvent(std::uint32_t i, double now, std::uint32_t& data) const override {
        const Particle& p = sys_.particles[i];
        const Centre& c = centre_[i];
        double best = exitTime(p, c.r);
        data = kRebuild;
        // Most centres are far from every face, and most boxes do not slide: what else may come first is
        // computed apart, for the few particles that have it (a leaf function, without registers to save).
        if (c.faces | sliding_) [[unlikely]]
            best = earlierAtTheBoundary(i, now, best, data);
        return std::max(best, now);
    }

    bool execute(std::uint32_t i, std::uint32_t data, double now) override {
        Particle& p = sys_.particles[i];
        p.streamTo(now);
        if (data != kRebuild) sys_.boundary->wrap(p, int(data / 2), data % 2 ? 1 : -1, now);
        lists_.startRebuild(i);
        int k[3];
        placeCentre(i, p.r, k);
        const std::uint32_t place = placeOf(centre_[i].r, k);
        if (sliding_) window_[i] = currentWindow(now);  // all 0 otherwise (a random line less per rebuild)
        // A scan by places reads i's new centre, not its word in the grid: the grid learns i's new cell after
        // it, when i's block has been asked for with the others (moved first, the word's write waited for that
        // line alone: 300 cycles a rebuild at N = 32 000). Other scans find the cells through the grid.
        const bool byPlaces = scansByPlaces();
        if (!byPlaces) moveInGrid(i, k, place);
        appendNearbyCentres(i, k, place);
        if (byPlaces) moveInGrid(i, k, place);
        lists_.updatePartners(i);
        prefetchCandidates(i);  // the new partners' records, which the prediction that follows reads
        return false;           // the trajectory (up to images) is unchanged: partners' predictions stay valid
    }

    void saveParticleState(ptree& element) const override {
        addRows(element, "Centres", built_ ? centre_.size() : loaded_.size(), [this](std::size_t i, std::string& out) {
            out += built_ ? row(centre_[i].r, centre_[i].rebuilt, window_[i])
                          : row(loaded_[i].centre, loaded_[i].rebuilt, loaded_[i].window);
        });
    }

    void loadParticleState(const ptree& element, const std::string& where) override {
        auto centres = element.get_child_optional("Centres");
        if (!centres)
            throw InputError(where + ": a state with <Events> needs <Centres> (the list centre of each particle)");
        TextRows rows(*centres, {"x", "y", "z", "rebuild", "window"}, where + "<Centres>", "row", 1);
        loaded_.clear();
        loaded_.reserve(sys_.size());
        while (loaded_.size() <= sys_.size() && rows.next()) {
            const long long rebuilt = rows.integer(3), window = rows.integer(4);
            const std::string row = where + "<Centres> row " + std::to_string(rows.row() + 1);
            if (rebuilt < 0)
                throw InputError(row + ": rebuild " + std::to_string(rebuilt) + " is negative (a sequence number)");
            if (rebuilt >= kRebuildLimit)
                throw InputError(row + ": rebuild " + std::to_string(rebuilt) +
                                 " is not below 2^61 = " + std::to_string(kRebuildLimit) + " (a sequence number)");
            if (window < 0 || window > INT32_MAX)
                throw InputError(row + ": window " + std::to_string(window) + " is negative or too large");
            loaded_.push_back(
                Saved{Vec3(rows.real(0), rows.real(1), rows.real(2)), std::uint64_t(rebuilt), std::int32_t(window)});
        }
        loadedFromFile_ = true;
        if (loaded_.size() != sys_.size())
            throw InputError(where + "<Centres>: expected " + std::to_string(sys_.size()) +
                             " rows of 5 numbers (x y z rebuild window), read " + std::to_string(loaded_.size()));
    }

    void forgetParticleState() override {
        loaded_.clear();
        built_ = false;
        loadedFromFile_ = false;
    }

private:
    static constexpr std::uint32_t kRebuild = 6;
    /// Rebuild sequence numbers are below this (61 bits in a Centre).
    static constexpr long long kRebuildLimit = 1ll << 61;
    using CellPlaces = neighbour_list::CellPlaces;
    /// A list entry packs the neighbour's id and its image code (< 75) in one word: compact lists matter more
    /// than the 2^25 particles this allows.
    static constexpr int kImageBits = Candidates::kImageBits;
    static constexpr std::size_t kMaxParticles = Candidates::kMaxPackedId;

    struct Saved {
        Vec3 centre;
        std::uint64_t rebuilt;
        std::int32_t window;
    };
    static std::string row(const Vec3& c, std::uint64_t rebuilt, std::int32_t window) {
        return formatDouble(c.x()) + " " + formatDouble(c.y()) + " " + formatDouble(c.z()) + " " +
               std::to_string(rebuilt) + " " + std::to_string(window) + "\n";
    }

    /// nextEvent's end for a particle whose centre is near a face, or in a sliding box: the earliest of `best`
    /// (the exit from the sphere, with data kRebuild), i's crossings of the faces within reach, and the end of
    /// its offset window, with data set to the earliest's.
    [[gnu::noinline]] double earlierAtTheBoundary(std::uint32_t i, double now, double best, std::uint32_t& data) const {
        const Particle& p = sys_.particles[i];
        const Vec3& L = sys_.boundary->length();
        for (unsigned axes = centre_[i].faces; axes; axes &= axes - 1) {
            const int a = __builtin_ctz(axes);
            const double v = p.v[a];
            if (v == 0) continue;
            const double dt = ((v > 0 ? L[a] : 0.0) - p.r[a]) / v;
            const double t = p.t + (dt > 0 ? dt : 0.0);
            if (t < best) {
                best = t;
                data = std::uint32_t(2 * a + (v > 0 ? 1 : 0));
            }
        }
        if (sliding_ && inBoundaryRow(i)) {
            // The end of the offset window is a rebuild, not a crossing: executing a face crossing's wrap
            // before the particle reaches the face would put it outside the box.
            const double end = windowEnd(i, now);
            if (end < best) best = end, data = kRebuild;
        }
        return best;
    }

    /// Time at which p, moving on a straight line, reaches distance sqrt(exitRadius2_) from c (it is inside).
    double exitTime(const Particle& p, const Vec3& c) const {
        return sphereExitTime(p.r.x() - c.x(), p.r.y() - c.y(), p.r.z() - c.z(), p.v.x(), p.v.y(), p.v.z(),
                              exitRadius2_, p.t);
    }

    // --- Offset windows (sliding images only) --------------------------------------------------------
    /// The window of a list made now: offsets [w * width, (w + windowCells_) * width], w in [0, n_x).
    std::int32_t currentWindow(double now) const {
        const int w = int(std::floor(sys_.boundary->offset(now) / grid_.width(0)));
        return std::clamp(w, 0, grid_.cells(0) - 1);
    }
    /// The offset now, less the start of i's window, unwrapped (the offset is kept modulo L_x).
    double offsetIntoWindow(std::uint32_t i, double now) const {
        const double Lx = sys_.boundary->length().x();
        double d = sys_.boundary->offset(now) - window_[i] * grid_.width(0);
        if (d < -0.5 * Lx) d += Lx;
        return d;
    }
    double windowEnd(std::uint32_t i, double now) const {
        const double left = windowCells_ * grid_.width(0) - offsetIntoWindow(i, now);
        return now + std::max(left, 0.0) / sys_.boundary->slidingVelocity();
    }
    /// The x image of a partner across the sliding boundary depends on the offset now (kept modulo L_x, it
    /// jumps by L_x once in a while): it is taken afresh from the centres, which are within reach of each other.
    void gatherAcrossSliding(std::uint32_t i, double now, Candidates& out) const {
        const std::uint32_t* entries = lists_.list(i);
        const double offset = sys_.boundary->offset(now), Lx = sys_.boundary->length().x();
        for (std::uint32_t k = 0; k < lists_.length(i); ++k) {
            const std::uint32_t j = entries[k] >> kImageBits;
            std::uint8_t image = Candidates::imageOf(entries[k]);
            const int ny = ImageCode::ny(image);
            if (ny != 0) {
                const int nx = int(std::rint((centre_[i].r.x() - centre_[j].r.x() - ny * offset) / Lx));
                image = ImageCode::pack(nx, ny, ImageCode::nz(image));
            }
            __builtin_prefetch(sys_.particles.data() + j);
            out.add(j, image);
        }
    }
    bool inBoundaryRow(std::uint32_t i) const {
        const int ky = grid_.row(grid_.cellOf(i));
        return ky == 0 || ky == grid_.cells(1) - 1;
    }

    void setUpGrid(double cutoff) {
        const Vec3& L = sys_.boundary->length();
        int n[3];
        CellGrid::cellsOfReach(L, cutoff, "NeighbourList", n);
        if (sliding_ && n[0] < 3 + windowCells_)
            throw InputError("NeighbourList: with Lees-Edwards images the box needs at least " +
                             std::to_string(3 + windowCells_) + " cells of sigma_max + shell along x (L_x = " +
                             formatDouble(L.x()) + " holds " + std::to_string(n[0]) + "); use more particles along x");
        grid_.setUp(n, L);
        // Places in the grid's words (passPlacesAvx2): where the AVX2 rebuild scan runs, with as many bits per
        // axis as the ids leave (4 up to 2^20 particles, 2 at 2^25).
        filterBits_ = 0;
        if (simdLevel_ >= SimdLevel::Avx2 && !sliding_)
            filterBits_ =
                std::min(4, (32 - int(std::bit_width(std::uint32_t(std::max<std::size_t>(sys_.size(), 2) - 1)))) / 3);
        grid_.useTags(3 * filterBits_);
        for (int a = 0; a < 3 && filterBits_; ++a) {
            unit_[a] = float(grid_.width(a) / (1 << filterBits_));
            inverseUnit_[a] = (1 << filterBits_) / grid_.width(a);
        }
        filterLimit2_ = float(cutoff * cutoff * (1 + 1e-5));
        cubeLimit2_ = 0;
        const double unit = grid_.width(0) / (1 << filterBits_);
        if (filterBits_ && grid_.width(1) == grid_.width(0) && grid_.width(2) == grid_.width(0))
            cubeLimit2_ = std::int32_t(std::min(std::floor(cutoff * cutoff * (1 + 1e-5) / (unit * unit)), 1e9));
        windowMargin_ = 1e-9 * L.x();
        cellMargin_ = 1e-9 * std::max({L.x(), L.y(), L.z()});
    }

    /// Centres, in order of preference: the saved ones, the ones this list already has (a new scheduler on
    /// the same system), the positions (a new or edited state: all "rebuilt" at once, sequence 0).
    void placeCentres() {
        if (loaded_.empty() && built_ && centre_.size() == sys_.size())
            for (std::size_t i = 0; i < sys_.size(); ++i)
                loaded_.push_back({centre_[i].r, centre_[i].rebuilt, window_[i]});
        centre_.resize(sys_.size());
        window_.assign(sys_.size(), sliding_ ? currentWindow(sys_.now) : 0);
        for (std::uint32_t i = 0; i < sys_.size(); ++i) {
            if (loaded_.empty()) {
                setCentre(i, sys_.particles[i].r, 0);
            } else {
                setCentre(i, loaded_[i].centre, loaded_[i].rebuilt);
                refuseOutsideTheBox(i);
                if (loadedFromFile_) refuseFarFromCentre(i);
                window_[i] = loaded_[i].window;
                if (window_[i] < 0 || window_[i] >= grid_.cells(0))
                    throw InputError("NeighbourList: saved window " + std::to_string(window_[i]) + " of particle " +
                                     std::to_string(i) + " is outside [0, " + std::to_string(grid_.cells(0)) + ")");
            }
        }
        decltype(loaded_)().swap(loaded_);  // freed: at N = 10^6 it is tens of MB while the lists are built
        loadedFromFile_ = false;
        built_ = true;
        lastRebuild_ = 0;
        for (const Centre& c : centre_) lastRebuild_ = std::max(lastRebuild_, c.rebuilt);
        std::vector<std::uint32_t> member(sys_.size());
        std::vector<std::uint32_t> places(filterBits_ ? sys_.size() : 0);
        for (std::uint32_t i = 0; i < sys_.size(); ++i) {
            int k[3];
            grid_.coordsOfPosition(centre_[i].r, k);
            member[i] = std::uint32_t(grid_.index(k[0], k[1], k[2]));
            if (filterBits_) places[i] = placeOf(centre_[i].r, k);
        }
        grid_.fill(member, places);
        straying_ = false;
        for (std::uint32_t i = 0; i < sys_.size(); ++i) noteStraying(i);
    }

    /// Whether i (rather than j) decides about the pair: the one rebuilt last; the higher id at a tie.
    bool decides(std::uint32_t i, std::uint32_t j) const {
        return centre_[i].rebuilt != centre_[j].rebuilt ? centre_[i].rebuilt > centre_[j].rebuilt : i > j;
    }

    void buildAllLists() {
        std::vector<std::uint32_t> counts(sys_.size(), 0);
        for (int pass = 0; pass < 2; ++pass) {
            // Pass 0 counts, so that the longest list (with room for a few more) sets the capacity.
            forEachParticleByCell([&](std::uint32_t i) {
                forEachNearbyCentre(i, [&](std::uint32_t j, std::uint8_t image, double r2) {
                    if (!(r2 < cutoff2_) || !decides(i, j)) return;
                    if (pass == 0) {
                        ++counts[i], ++counts[j];
                        return;
                    }
                    lists_.append(i, j, image);
                    lists_.append(j, i, PairLists::mirrored(image));
                });
            });
            if (pass == 0) {
                const std::uint32_t longest = counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
                lists_.reset(sys_.size(), PairLists::capacityFor(longest));
            }
        }
    }
    /// Every particle, cell by cell: the centres that a particle's search reads were then mostly read for the
    /// one before (in id order, at N = 10^6, nearly every one missed every cache: a minute of start-up).
    template <class Visit>
    void forEachParticleByCell(Visit&& visit) const {
        for (std::size_t c = 0; c < grid_.size(); ++c) {
            const std::uint32_t* block = grid_.block(c);
            for (std::uint32_t s = 1, end = block[0] + 1; s < end; ++s) visit(grid_.idOf(block[s]));
        }
    }

    /// Along one axis, what the cells below, at and above i's (index 0, 1, 2) bring to a rebuild's scan.
    struct AxisAround {
        std::ptrdiff_t words[3];  ///< the cell's index along the axis times the grid's step along it, in words
        /// Its part of the cell's record: along the axis its offset in units of places less i's place, and its
        /// part of the image code (the records of a cell's three axes add up to the cell's).
        CellPlaces::Cell part[3];
        /// The squared distance along the axis from i's centre to the cell, less the margin every centre may
        /// stray from its cell (see noteStraying); 0 for i's own cell, and for all if centres strayed further.
        double gap2[3];
    };
    /// The parts along axis a of the cells around i's (cell coordinates k; i's centre ci, whose place is own).
    AxisAround axisAround(int a, const int k[3], const Vec3& ci, std::uint32_t own) const {
        AxisAround around;
        const double w = grid_.width(a);
        const double below = std::max(0.0, ci[a] - k[a] * w - 2 * cellMargin_);
        const double above = std::max(0.0, (k[a] + 1) * w - ci[a] - 2 * cellMargin_);
        around.gap2[0] = straying_ ? 0.0 : below * below;
        around.gap2[1] = 0.0;
        around.gap2[2] = straying_ ? 0.0 : above * above;
        const int side = 1 << filterBits_;
        const int mine = int(own >> ((2 - a) * filterBits_) & std::uint32_t(side - 1));
        const int step[3] = {1, grid_.cells(0), grid_.cells(0) * grid_.cells(1)};
        const std::ptrdiff_t stride = grid_.block(1) - grid_.block(0);
#pragma GCC unroll 3
        for (int d = 0; d < 3; ++d) {
            int x = k[a] + d - 1, n = 0;
            CellGrid::wrapIndex(x, n, grid_.cells(a));
            around.words[d] = std::ptrdiff_t(x) * step[a] * stride;
            around.part[d] = {0, 0, 0, ImageCode::term(a, n)};
            (a == 0 ? around.part[d].x : a == 1 ? around.part[d].y : around.part[d].z) = (d - 1) * side - mine;
        }
        return around;
    }

    /// Two cells' records added field by field: in one SSE2 addition where there is one (GCC makes four of the
    /// plain sum).
    static CellPlaces::Cell add(const CellPlaces::Cell& a, const CellPlaces::Cell& b) {
#ifdef __SSE2__
        CellPlaces::Cell sum;
        _mm_store_si128(reinterpret_cast<__m128i*>(&sum),
                        _mm_add_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(&a)),
                                      _mm_load_si128(reinterpret_cast<const __m128i*>(&b))));
        return sum;
#else
        return {a.x + b.x, a.y + b.y, a.z + b.z, a.image + b.image};
#endif
    }

    /// The first pass of a rebuild's scan: the blocks of the 27 cells around i's (cell coordinates k) that are
    /// not wholly beyond the cutoff from i's centre (~7 of 26 are, on average: their centres could not be
    /// listed anyway), each asked for, with what passPlacesAvx2 needs of it; returns how many. The cells are
    /// taken in the order of CellGrid::forEachRowAround, then x, and without a branch: each is written, and
    /// counted if within reach (a branch per cell was 16 mispredicted per rebuild). A block asked for and not
    /// counted costs a prefetch. Per-axis parts are found once and summed per row and cell, a cell's offsets
    /// and image code in one 16-byte record: with the rest of the scan's set-up ~900 instructions per rebuild,
    /// against ~1 600 for a loop over axes and cells writing each field of a cell to an array of its own.
    int cellsWithinReach(std::uint32_t i, const int k[3], std::uint32_t own, const std::uint32_t* blocks[27],
                         CellPlaces& places) const {
        const Vec3& ci = centre_[i].r;
        const AxisAround x = axisAround(0, k, ci, own), y = axisAround(1, k, ci, own), z = axisAround(2, k, ci, own);
        const double reach2 = cutoff2_ * (1 + 1e-9);
        const std::uint32_t* first = grid_.block(0);
        int cells = 0;
        for (int dz = 0; dz < 3; ++dz)
            for (int dy = 0; dy < 3; ++dy) {
                const std::uint32_t* row = first + (y.words[dy] + z.words[dz]);
                const double gyz = z.gap2[dz] + y.gap2[dy];
                const CellPlaces::Cell inRow = add(y.part[dy], z.part[dz]);
#pragma GCC unroll 3
                for (int dx = 0; dx < 3; ++dx) {
                    blocks[cells] = row + x.words[dx];
                    __builtin_prefetch(blocks[cells]);
                    places.cell[cells] = add(inRow, x.part[dx]);
                    cells += !(gyz + x.gap2[dx] > reach2);
                }
            }
        return cells;
    }

    /// A rebuild's scan: i's list gets every centre within the cutoff, in forEachNearbyCentre's order. Without
    /// a sliding boundary it goes in three passes: the blocks of the cells within reach are asked for
    /// (prefetched), then their ids are read, each centre asked for as its id is read, then the distances are
    /// compared. In one pass the processor discarded the loads it had started for the next centres at each
    /// unpredictable comparison, and for the next cells at each cell's end; the one pass with AVX-512's
    /// comparisons of 8 centres at a time is no exception (0.87-0.89 of these three passes per collision).
    /// k: the coordinates of i's cell; own: the place of i's centre in it (placeOf).
    void appendNearbyCentres(std::uint32_t i, const int k[3], std::uint32_t own) {
        if (sliding_) return forEachNearbyCentre(i, AppendWithinCutoff{*this, i});
        const std::uint32_t* blocks[27];
        CellPlaces places;  // for passPlacesAvx2; its image codes serve the scalar passes too
        const int cells = cellsWithinReach(i, k, own, blocks, places);
        const Vec3& ci = centre_[i].r;
        const Centre* centres = centre_.data();
        std::uint32_t ends[27];
        // Scratch for 27 full cells (and a vector's tail), so the passes below write through plain pointers (a
        // push_back checked the capacity at every id), and the list is counted in a register and stored once (an
        // append per centre read and wrote the length in memory, and checked for a full row).
        const std::size_t room = 27 * std::size_t(grid_.capacity()) + 8;
        if (nearby_.size() < room) nearby_.resize(room), kept_.resize(room);
        std::uint32_t* entries = nearby_.data();  // packed: id and image, as the list will hold them
#ifdef RICOCHET_AVX2
        if (scansByPlaces()) {
            const neighbour_list::PlaceFilter filter{
                filterBits_, {unit_[0], unit_[1], unit_[2]}, filterLimit2_, grid_.tagBits(), cubeLimit2_};
            const std::uint32_t passed = neighbour_list::passPlacesAvx2(blocks, places, cells, filter, entries);
            return lists_.assign(i, kept_.data(), keepWithinCutoffAvx2(i, entries, passed));
        }
#endif
        std::uint32_t found = 0;
        for (int c = 0; c < cells; ++c) {
            const std::uint32_t* block = blocks[c];
            for (std::uint32_t s = 1, end = block[0] + 1; s < end; ++s) {
                const std::uint32_t j = grid_.idOf(block[s]);
                __builtin_prefetch(centres + j);
                entries[found++] = Candidates::pack(j, std::uint8_t(places.cell[c].image));
            }
            ends[c] = found;
        }
#ifdef RICOCHET_AVX2
        if (simdLevel_ >= SimdLevel::Avx2)
            return lists_.assign(i, kept_.data(), keepWithinCutoffAvx2(i, entries, found));
#endif
        const Vec3& L = sys_.boundary->length();
        std::uint32_t* kept = kept_.data();
        std::uint32_t listed = 0;
        for (std::uint32_t c = 0, s = 0; c < std::uint32_t(cells); ++c) {
            const std::uint8_t image = std::uint8_t(places.cell[c].image);
            const int nx = ImageCode::nx(image), ny = ImageCode::ny(image), nz = ImageCode::nz(image);
            for (; s < ends[c]; ++s) {
                const std::uint32_t j = Candidates::idOf(entries[s]);
                kept[listed] = entries[s];  // written either way, counted if within the cutoff
                listed += (j != i) & (squaredNorm(separation(ci, centres[j].r, nx, ny, nz, L)) < cutoff2_);
            }
        }
        lists_.assign(i, kept, listed);
    }

#ifdef RICOCHET_AVX2
    /// The last pass of appendNearbyCentres with AVX2 (neighbour_list::keepWithinCutoffAvx2), into kept_.
    std::uint32_t keepWithinCutoffAvx2(std::uint32_t i, std::uint32_t* entries, std::uint32_t found) {
        const neighbour_list::Centres centres{centre_.data()->r.data(), centre_[i].r, sys_.boundary->length(),
                                              cutoff2_};
        return neighbour_list::keepWithinCutoffAvx2(i, centres, entries, found, kept_.data());
    }
#endif

    /// Calls visit(j, image, r2) for every other centre that may be within reach of i's, with r2 the squared
    /// distance from i's centre to that image of j's centre (across a sliding boundary: the least over i's
    /// offset window). The difference is taken centre minus centre, then the image is applied, so inside
    /// the box i and j obtain exactly opposite vectors: the criterion is symmetric to the last bit.
    template <class Visit>
    void forEachNearbyCentre(std::uint32_t i, Visit&& visit) const {
        int k[3];
        grid_.coords(grid_.cellOf(i), k);
        grid_.forEachRowAround(k, [&](int y, int z, int ny, int nz, bool) {
            if (sliding_ && ny != 0) return visitStrip(i, k[0], y, z, ny, nz, visit);
            for (int dx = -1; dx <= 1; ++dx) {
                int x = k[0] + dx, nx = 0;
                CellGrid::wrapIndex(x, nx, grid_.cells(0));
                visitCell(i, grid_.index(x, y, z), nx, ny, nz, visit);
            }
        });
    }

    /// Across the sliding boundary: the 3 + windowCells_ cells of the row whose images come within one cell
    /// of i's column while the offset is in i's window (ny = +1: images at x + offset; ny = -1: x - offset).
    template <class Visit>
    void visitStrip(std::uint32_t i, int kx, int y, int z, int ny, int nz, Visit& visit) const {
        const int w = window_[i];
        const int first = ny > 0 ? kx - 1 - windowCells_ - w : kx - 1 + w;
        for (int d = 0; d < 3 + windowCells_; ++d) {
            const int raw = first + d;
            const int x = ((raw % grid_.cells(0)) + grid_.cells(0)) % grid_.cells(0);
            visitCell(i, grid_.index(x, y, z), (raw - x) / grid_.cells(0), ny, nz, visit);
        }
    }

    /// The visit of a rebuild: i's list gets every centre within the cutoff.
    struct AppendWithinCutoff {
        NeighbourList& list;
        std::uint32_t i;
        void operator()(std::uint32_t j, std::uint8_t image, double r2) const {
            if (r2 < list.cutoff2_) list.lists_.append(i, j, image);
        }
    };

    /// Centre ci less the image (nx, ny, nz) of centre cj, component by component. Every scan computes its
    /// distances with this and squaredNorm, so all make the same lists to the last bit.
    static Vec3 separation(const Vec3& ci, const Vec3& cj, int nx, int ny, int nz, const Vec3& L) {
        double ex = ci.x() - cj.x(), ey = ci.y() - cj.y(), ez = ci.z() - cj.z();
        if (nx) ex -= nx * L.x();
        if (ny) ey -= ny * L.y();
        if (nz) ez -= nz * L.z();
        return Vec3(ex, ey, ez);
    }
    static double squaredNorm(const Vec3& e) { return (e.x() * e.x() + e.y() * e.y()) + e.z() * e.z(); }

    template <class Visit>
    void visitCell(std::uint32_t i, int cell, int nx, int ny, int nz, Visit& visit) const {
#ifdef RICOCHET_AVX512
        if constexpr (std::is_same_v<std::decay_t<Visit>, AppendWithinCutoff>)
            if (simdLevel_ == SimdLevel::Avx512 && !(sliding_ && ny)) {
                const neighbour_list::Centres centres{centre_.data()->r.data(), centre_[i].r, sys_.boundary->length(),
                                                      cutoff2_};
                return neighbour_list::appendWithinAvx512(visit.list.lists_, i, grid_.block(std::size_t(cell)),
                                                          grid_.tagBits(), centres, nx, ny, nz);
            }
#endif
        const std::uint32_t* block = grid_.block(std::size_t(cell));
        const std::uint8_t image = ImageCode::pack(nx, ny, nz);
        const Vec3& ci = centre_[i].r;
        const Vec3& L = sys_.boundary->length();
        for (std::uint32_t s = 1, end = block[0] + 1; s < end; ++s) {
            const std::uint32_t j = grid_.idOf(block[s]);
            if (j == i) continue;
            Vec3 e = separation(ci, centre_[j].r, nx, ny, nz, L);
            if (sliding_ && ny) e.x() = nearestOverWindow(i, e.x(), ny);
            visit(j, image, squaredNorm(e));
        }
    }

    /// x separation ex - ny * offset closest to zero for offsets in i's window (with a margin for rounding).
    double nearestOverWindow(std::uint32_t i, double ex, int ny) const {
        const double start = window_[i] * grid_.width(0) - windowMargin_;
        const double end = (window_[i] + windowCells_) * grid_.width(0) + windowMargin_;
        const double a = ex - ny * start, b = ex - ny * end;
        if ((a > 0) != (b > 0)) return 0;
        return std::min(std::fabs(a), std::fabs(b));
    }

    /// Axes (bit a for axis a) along which a particle centred at c may reach a face of the box before it
    /// leaves its bounding sphere. Along any other axis the sphere, even widened by another shell/2 (a margin
    /// that no rounding of the two times comes near), lies inside the box: the exit comes first, so the face's
    /// crossing time could never be the earliest and nextEvent does not compute it (a division saved).
    unsigned facesWithinReach(const Vec3& c) const {
        const Vec3& L = sys_.boundary->length();
        const auto near = [&](int a) { return unsigned(!(c[a] >= shell_ && c[a] <= L[a] - shell_)); };
        return near(0) | near(1) << 1 | near(2) << 2;
    }

    /// Whether a rebuild's scan goes by places (passPlacesAvx2): where they are kept, and while no centre strays
    /// from its cell (the bound they give assumes each centre inside its own).
    bool scansByPlaces() const { return filterBits_ && !straying_; }

    /// The place of centre c in its cell: per axis, the floor of its position in the cell in units of
    /// width / 2^filterBits_, clamped to [0, 2^filterBits_ - 1], packed x, y, z from the top (0 without places).
    std::uint32_t placeOf(const Vec3& c, const int k[3]) const {
        if (!filterBits_) return 0;
        const int top = (1 << filterBits_) - 1;
        std::uint32_t place = 0;
        for (int a = 0; a < 3; ++a) {
            const double units = (c[a] - k[a] * grid_.width(a)) * inverseUnit_[a];
            place = (place << filterBits_) | std::uint32_t(CellGrid::floorWithin(units, top));
        }
        return place;
    }

    /// i's centre is r, of a list made at the rebuild of sequence number `rebuilt`.
    void setCentre(std::uint32_t i, const Vec3& r, std::uint64_t rebuilt) {
        centre_[i].r = r;
        centre_[i].rebuilt = rebuilt;
        centre_[i].faces = facesWithinReach(r);
    }
    /// i's centre is now r, in the cell of coordinates k (set here); the grid is not told (moveInGrid).
    void placeCentre(std::uint32_t i, const Vec3& r, int k[3]) {
        setCentre(i, r, ++lastRebuild_);
        grid_.coordsOfPosition(r, k);
        noteStraying(i, k);
    }
    /// The grid learns i's cell (coordinates k) and place (placeOf its centre).
    void moveInGrid(std::uint32_t i, const int k[3], std::uint32_t place) {
        grid_.move(i, std::uint32_t(grid_.index(k[0], k[1], k[2])), place);
    }
    /// Saved centres are positions of particles inside the box (wrapped): one outside it is an edit gone wrong.
    void refuseOutsideTheBox(std::uint32_t i) const {
        const Vec3& L = sys_.boundary->length();
        for (int a = 0; a < 3; ++a)
            if (!(centre_[i].r[a] >= -cellMargin_ && centre_[i].r[a] <= L[a] + cellMargin_))
                throw InputError("NeighbourList: <Centres> row " + std::to_string(i + 1) + ": the centre's " +
                                 std::string(1, "xyz"[a]) + " = " + formatDouble(centre_[i].r[a]) +
                                 " lies outside the box [0, " + formatDouble(L[a]) + "]");
    }
    /// A particle stays within shell/2 of its list's centre (it rebuilds when it leaves that sphere or the box):
    /// one farther away may meet particles its list lacks.
    void refuseFarFromCentre(std::uint32_t i) const {
        const double distance = (sys_.particles[i].r - centre_[i].r).norm();
        if (distance > 0.5 * shell_ * (1 + 1e-6))
            throw InputError("NeighbourList: <Centres> row " + std::to_string(i + 1) + ": particle " +
                             std::to_string(i) + " lies " + formatDouble(distance) +
                             " from its list's centre, more than shell/2 = " + formatDouble(0.5 * shell_) +
                             "; the saved centres do not belong to these particles: "
                             "'ricochet edit STATE -o OUT --forget-events' drops them with the events");
    }
    /// A centre may lie outside its cell by rounding (cellOfPosition clamps and floors); leaving out cells
    /// beyond the cutoff (appendNearbyCentres) is exact only while every centre is within cellMargin_ of its
    /// cell. One that is not (an edited state, say) turns that off for good: slower, never wrong.
    void noteStraying(std::uint32_t i) {
        int k[3];
        grid_.coords(grid_.cellOf(i), k);
        noteStraying(i, k);
    }
    /// The same, for i's centre in the cell of coordinates k.
    void noteStraying(std::uint32_t i, const int k[3]) {
        for (int a = 0; a < 3; ++a) {
            const double w = grid_.width(a), x = centre_[i].r[a];
            if (!(x >= k[a] * w - cellMargin_ && x <= (k[a] + 1) * w + cellMargin_)) straying_ = true;
        }
    }

    System& sys_;
    double shell_;
    /// Offset window of a boundary-row particle, in grid cells. At least 2, so that a window that starts a
    /// rounding error early still lasts a cell: no rebuild loops at one instant.
    int windowCells_;
    bool simd_;  ///< the parameter
    /// What the rebuild scans use: the parameter, the processor and RICOCHET_SIMD (AVX2 or AVX-512: places,
    /// then keepWithinCutoffAvx2; next to a sliding boundary, AVX-512: appendWithinAvx512 per cell; scalar
    /// otherwise).
    SimdLevel simdLevel_;
    double cutoff2_ = 0, exitRadius2_ = 0, windowMargin_ = 0, cellMargin_ = 0;
    /// Places (passPlacesAvx2): bits per axis (0: none), the unit along each axis, the squared cutoff a hair
    /// larger, in floats, and with cubic cells in squared units (PlaceFilter::cubeLimit2).
    int filterBits_ = 0;
    float unit_[3] = {1, 1, 1};
    double inverseUnit_[3] = {1, 1, 1};
    float filterLimit2_ = 0;
    std::int32_t cubeLimit2_ = 0;
    bool straying_ = false;  ///< a centre lies farther than cellMargin_ outside its cell (see noteStraying)
    bool sliding_ = false;
    // Per particle (saved): the centre of its bounding sphere, the sequence number of its last rebuild, and
    // its offset window.
    /// A list's centre and the sequence number of its last rebuild, 32 bytes: a centre alone (24) spanned two
    /// lines one time in four, and the sequence number, written at each rebuild, was a line of its own.
    /// The faces the particle may reach before it leaves the sphere (facesWithinReach of r) share the word: a
    /// function of the centre, found once per rebuild instead of at each prediction.
    struct alignas(32) Centre {
        Vec3 r;
        std::uint64_t rebuilt : 61;
        std::uint64_t faces : 3;
    };
    static_assert(sizeof(Centre) == 32, "two centres to a cache line, none across two");
    LargeVector<Centre> centre_;  ///< in huge pages once large: read at random
    std::vector<std::int32_t> window_;
    std::uint64_t lastRebuild_ = 0;
    std::vector<Saved> loaded_;
    bool loadedFromFile_ = false;  ///< loaded_ came from a file (and is checked against the positions)
    bool built_ = false;
    CellGrid grid_;  ///< of the centres
    PairLists lists_;
    std::vector<std::uint32_t> nearby_;  ///< scratch of appendNearbyCentres: the ids of the 27 cells
    std::vector<std::uint32_t> kept_;    ///< scratch of appendNearbyCentres: the entries of the new list
};

RICOCHET_REGISTER_PLUGIN(Neighbourhood, NeighbourList)

}  // namespace ricochet
