// Neighbourhood "CellList": a grid of cells at least one interaction range wide; each particle sees the 27
// cells around its own. Leaving a cell is an event of the particle (lazy: only the particle that crosses
// is streamed). Cell membership is saved with a live state so a continuation is exact.
//
// Sliding (Lees-Edwards) images: a particle in the top or bottom row of cells sees, across the y boundary, the
// image row displaced by the offset delta(t). It looks at a strip of cells there wide enough for every offset
// until delta has moved on by kStripSlack cell widths; then its neighbourhood changes without it moving, so
// that moment is one of its events ("strip refresh") and it is re-predicted.
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"
#include "ricochet/text_util.hpp"

#include <cmath>
#include <sstream>

namespace ricochet {

class CellList : public Neighbourhood {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema =
            PluginSchema("Neighbourhood", "CellList", "Cell lists; cell crossings are particle events.")
                .real("min_cell_width", "0", "sigma",
                      "lower bound on the cell width (0: the interaction range, the largest diameter)", 0);
        return schema;
    }

    CellList(const Config& config, System& system) : sys_(system), minWidth_(config.real("min_cell_width")) {}

    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override { out.set("min_cell_width", minWidth_); }

    void build() override {
        const Vec3& L = sys_.boundary->length();
        sliding_ = sys_.boundary->slidingVelocity() != 0;
        // Very dilute systems would need an enormous grid: keep it at no more than ~2 cells per particle.
        const double sparse = std::cbrt(sys_.volume() / (2.0 * double(sys_.size())));
        const double width = std::max({sys_.interaction->range(), minWidth_, sparse});
        for (int a = 0; a < 3; ++a) {
            n_[a] = int(std::floor(L[a] / width));
            if (n_[a] < 3)
                throw InputError("CellList: the box is too small: L_" + std::string(1, "xyz"[a]) + " = " +
                                 formatDouble(L[a]) + " holds " + std::to_string(n_[a]) + " cells of width " +
                                 formatDouble(width) + " (at least 3 are needed" +
                                 (sparse > std::max(sys_.interaction->range(), minWidth_)
                                      ? std::string("; cells are at least (V / 2N)^(1/3) wide, at most 2 per particle, so a "
                                                    "box of 3x3x3 cells needs N >= 14 particles, this state has ") +
                                            std::to_string(sys_.size())
                                      : std::string(", i.e. L >= 3 sigma_max")) +
                                 "); use more particles");
            width_[a] = L[a] / n_[a];
        }
        if (sliding_ && n_[0] < 3 + kStripSlack)
            throw InputError("CellList: with Lees-Edwards images the box needs at least " + std::to_string(3 + kStripSlack) +
                             " cells along x (L_x = " +
                             formatDouble(L.x()) + " holds " + std::to_string(n_[0]) + "); use more particles along x");
        const std::size_t cells = std::size_t(n_[0]) * n_[1] * n_[2];
        // Membership, in order of preference: the saved one (a state with events), the one this list already
        // tracks (a new scheduler on the same system), the positions (a new or edited state). Positions are
        // last because a particle that has just crossed a face may round back into the cell it left.
        if (loaded_.empty() && built_ && cell_.size() == sys_.size()) loaded_ = cell_;
        cell_.assign(sys_.size(), 0);
        for (std::uint32_t i = 0; i < sys_.size(); ++i) {
            std::uint32_t c = loaded_.empty() ? cellOfPosition(sys_.particles[i].r) : loaded_[i];
            if (c >= cells) throw InputError("CellList: saved cell " + std::to_string(c) + " of particle " + std::to_string(i) + " is outside the grid");
            cell_[i] = c;
        }
        loaded_.clear();
        built_ = true;
        // Capacity per cell: the fullest cell, rounded up to a multiple of 4 with some room to spare (a cell
        // that fills up later doubles the capacity of all: rare, O(cells)).
        std::vector<std::uint32_t> fill(cells, 0);
        std::uint32_t fullest = 0;
        for (std::uint32_t c : cell_) fullest = std::max(fullest, ++fill[c]);
        layout(std::max<std::uint32_t>(7, (fullest + 1) | 3u));  // count + ids: a multiple of 4 words
    }

    void gather(std::uint32_t i, double now, Candidates& out) const override {
        // The 27 cells around i's own, as nine runs of three cells along x. Each partner's hot record is
        // prefetched here, so the interaction finds it in cache when it predicts.
        const Particle* particles = sys_.particles.data();
        const std::uint32_t* cells = cells_.data();
        const std::size_t stride = stride_;
        int k[3];
        coords(cell_[i], k);
        int xs[3], nxs[3];
        for (int d = 0; d < 3; ++d) {
            xs[d] = k[0] + d - 1, nxs[d] = 0;
            wrapIndex(xs[d], nxs[d], n_[0]);
        }
        for (int dz = -1; dz <= 1; ++dz) {
            int z = k[2] + dz, nz = 0;
            wrapIndex(z, nz, n_[2]);
            for (int dy = -1; dy <= 1; ++dy) {
                int y = k[1] + dy, ny = 0;
                wrapIndex(y, ny, n_[1]);
                const std::size_t row = std::size_t(n_[0]) * std::size_t(y + n_[1] * z);
                if (sliding_ && ny != 0) {
                    gatherStrip(i, k[0], ny, nz, row, now, out);
                    continue;
                }
                for (int d = 0; d < 3; ++d) {
                    const std::uint32_t* block = cells + (row + std::size_t(xs[d])) * stride;
                    const std::uint8_t image = ImageCode::pack(nxs[d], ny, nz);
                    for (std::uint32_t s = 1, end = block[0] + 1; s < end; ++s) {
                        const std::uint32_t j = block[s];
                        if (j == i) continue;
                        __builtin_prefetch(particles + j);
                        out.add(j, image);
                    }
                }
            }
        }
    }

    double nextEvent(std::uint32_t i, double now, std::uint32_t& data) const override {
        const Particle& p = sys_.particles[i];
        int k[3];
        coords(cell_[i], k);
        double best = INFINITY;
        for (int a = 0; a < 3; ++a) {
            const double v = p.v[a];
            if (v == 0) continue;
            const double face = v > 0 ? (k[a] + 1 == n_[a] ? sys_.boundary->length()[a] : (k[a] + 1) * width_[a])
                                      : k[a] * width_[a];
            double dt = (face - p.r[a]) / v;
            double t = std::max(p.t + (dt > 0 ? dt : 0.0), now);  // already past the face: cross now
            if (t < best) {
                best = t;
                data = std::uint32_t(2 * a + (v > 0 ? 1 : 0));
            }
        }
        if (sliding_ && (k[1] == 0 || k[1] == n_[1] - 1)) {
            const double refresh = now + (double(stripShift(now) + kStripSlack) * width_[0] - sys_.boundary->offset(now)) /
                                             sys_.boundary->slidingVelocity();
            if (refresh < best) {
                best = refresh;
                data = kStripRefresh;
            }
        }
        return best;
    }

    bool execute(std::uint32_t i, std::uint32_t data, double now) override {
        if (data == kStripRefresh) return false;  // nothing moves: the particle is only re-predicted
        Particle& p = sys_.particles[i];
        p.streamTo(now);
        const int axis = int(data / 2);
        const int direction = data % 2 ? 1 : -1;
        int k[3];
        coords(cell_[i], k);
        k[axis] += direction;
        if (k[axis] == n_[axis]) {
            k[axis] = 0;
            sys_.boundary->wrap(p, axis, +1, now);
        } else if (k[axis] < 0) {
            k[axis] = n_[axis] - 1;
            sys_.boundary->wrap(p, axis, -1, now);
        }
        if (axis == 1 && sliding_ && (k[1] == 0 || k[1] == n_[1] - 1) && (direction > 0) == (k[1] == 0))
            k[0] = std::clamp(int(std::floor(p.r.x() / width_[0])), 0, n_[0] - 1);  // wrapped: x moved by the offset
        remove(i);
        insert(i, std::uint32_t(index(k[0], k[1], k[2])));
        return false;  // the trajectory (up to images) is unchanged: partners' predictions stay valid
    }

    void saveParticleState(ptree& element) const override {
        const std::vector<std::uint32_t>& cells = built_ ? cell_ : loaded_;  // loaded but never built: as read
        std::string text = "\n";
        for (std::size_t i = 0; i < cells.size(); ++i) text += std::to_string(cells[i]) + ((i + 1) % 16 ? " " : "\n");
        element.add("Cells", text + "\n");
    }

    void loadParticleState(const ptree& element, const std::string& where) override {
        auto cells = element.get_child_optional("Cells");
        if (!cells) throw InputError(where + ": a state with <Events> needs <Cells> (cell of each particle)");
        std::istringstream in(cells->get_value<std::string>());
        loaded_.clear();
        long long c;
        while (in >> c) {
            if (c < 0) throw InputError(where + "<Cells>: negative cell index");
            loaded_.push_back(std::uint32_t(c));
        }
        if (!in.eof() || loaded_.size() != sys_.size())
            throw InputError(where + "<Cells>: expected " + std::to_string(sys_.size()) + " cell indices, read " + std::to_string(loaded_.size()));
    }

    void forgetParticleState() override {
        loaded_.clear();
        built_ = false;
    }

private:
    static constexpr std::uint32_t kStripRefresh = 6;
    /// The strip is valid while the offset moves this many cell widths: wider strips cost more candidates
    /// per prediction across the boundary, narrower ones more refresh events. 2 measured best (doc/performance.md).
    static constexpr int kStripSlack = 2;

    /// Whole cell widths in the offset now; a hair of tolerance so that at a refresh, landing a rounding
    /// error short of the multiple still counts as having reached it (no zero-time refresh loops).
    int stripShift(double now) const {
        return int(std::floor(sys_.boundary->offset(now) / width_[0] + 1e-9));
    }

    /// Across the y boundary (image ny = +1: x_j + delta; ny = -1: x_j - delta) the 3 + kStripSlack cells whose
    /// images can come within one cell of i's column before delta has moved on by kStripSlack cell widths.
    void gatherStrip(std::uint32_t i, int kx, int ny, int nz, std::size_t row, double now, Candidates& out) const {
        const Particle* particles = sys_.particles.data();
        const int shift = stripShift(now);
        const int first = ny > 0 ? kx - 1 - kStripSlack - shift : kx - 1 + shift;
        for (int d = 0; d < 3 + kStripSlack; ++d) {
            const int raw = first + d;
            const int c = ((raw % n_[0]) + n_[0]) % n_[0];
            const int nx = (raw - c) / n_[0];
            const std::uint32_t* block = cells_.data() + (row + std::size_t(c)) * stride_;
            const std::uint8_t image = ImageCode::pack(nx, ny, nz);
            for (std::uint32_t s = 1, end = block[0] + 1; s < end; ++s) {
                const std::uint32_t j = block[s];
                if (j == i) continue;
                __builtin_prefetch(particles + j);
                out.add(j, image);
            }
        }
    }

    static void wrapIndex(int& k, int& image, int n) {
        if (k < 0) k += n, image = -1;
        else if (k >= n) k -= n, image = 1;
    }
    int index(int x, int y, int z) const { return x + n_[0] * (y + n_[1] * z); }
    void coords(std::uint32_t c, int k[3]) const {
        k[0] = int(c % std::uint32_t(n_[0]));
        c /= std::uint32_t(n_[0]);
        k[1] = int(c % std::uint32_t(n_[1]));
        k[2] = int(c / std::uint32_t(n_[1]));
    }
    std::uint32_t cellOfPosition(const Vec3& r) const {
        int k[3];
        for (int a = 0; a < 3; ++a) k[a] = std::clamp(int(std::floor(r[a] / width_[a])), 0, n_[a] - 1);
        return std::uint32_t(index(k[0], k[1], k[2]));
    }
    /// Cell arrays: cell c is the block cells_[c * stride_ ...]: its member count, then that many ids;
    /// slot_[i] is i's place in its block. Their order within a cell is irrelevant (a prediction is a minimum
    /// over a total order), so it need not be saved: cell_ alone is.
    void layout(std::uint32_t capacity) {
        stride_ = capacity + 1;
        const std::size_t cells = std::size_t(n_[0]) * n_[1] * n_[2];
        cells_.assign(cells * stride_, 0);
        slot_.assign(sys_.size(), 0);
        for (std::uint32_t i = 0; i < sys_.size(); ++i) insert(i, cell_[i]);
    }
    void insert(std::uint32_t i, std::uint32_t c) {
        cell_[i] = c;
        std::uint32_t* block = cells_.data() + std::size_t(c) * stride_;
        if (block[0] + 1 == stride_) {
            layout(2 * (stride_ - 1));  // full: double every cell's capacity (re-inserts i too)
            return;
        }
        slot_[i] = ++block[0];
        block[block[0]] = i;
    }
    void remove(std::uint32_t i) {
        std::uint32_t* block = cells_.data() + std::size_t(cell_[i]) * stride_;
        const std::uint32_t last = block[block[0]--];
        block[slot_[i]] = last;
        slot_[last] = slot_[i];
    }

    System& sys_;
    double minWidth_;
    int n_[3] = {0, 0, 0};
    double width_[3] = {1, 1, 1};
    std::uint32_t stride_ = 1;
    std::vector<std::uint32_t> cells_, slot_;
    std::vector<std::uint32_t> cell_;  ///< cell of each particle (saved)
    std::vector<std::uint32_t> loaded_;
    bool built_ = false;
    bool sliding_ = false;
};

RICOCHET_REGISTER_PLUGIN(Neighbourhood, CellList)

}  // namespace ricochet
