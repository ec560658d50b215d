#include "ricochet/diagnostics.hpp"

#include "ricochet/text_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ricochet {

std::vector<Overlap> findOverlaps(const System& sys, double tolerance, std::size_t limit) {
    std::vector<Overlap> found;
    const std::size_t n = sys.size();
    if (n < 2) return found;
    const Vec3 L = sys.boundary->length();
    const double reach = sys.maxDiameter();
    int cells[3];
    for (int a = 0; a < 3; ++a) cells[a] = std::max(1, int(std::min(L[a] / reach, double(1 << 10))));  // (no int overflow)
    // No more cells than twice the particles (a sparse box): wider cells only mean more pairs tried.
    auto cellCount = [&] { return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]); };
    while (cellCount() > 2 * n) *std::max_element(cells, cells + 3) /= 2;
    auto key = [&](int x, int y, int z) {
        x = (x % cells[0] + cells[0]) % cells[0];
        y = (y % cells[1] + cells[1]) % cells[1];
        z = (z % cells[2] + cells[2]) % cells[2];
        return std::size_t(x) + std::size_t(cells[0]) * (std::size_t(y) + std::size_t(cells[1]) * std::size_t(z));
    };
    auto homeOf = [&](const Vec3& r, int a) {
        const double x = r[a] - std::floor(r[a] / L[a]) * L[a];
        return std::min(int(x / L[a] * cells[a]), cells[a] - 1);
    };
    // The particles of each cell in id order, by counting sort: 12 bytes per particle, where a hash map of
    // vectors took ~150 at N = 10^6 (the largest part of a state's load).
    std::vector<std::uint32_t> cellOf(n), start(cellCount() + 1, 0), members(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        const Vec3 r = sys.particles[i].positionAt(sys.now);
        cellOf[i] = std::uint32_t(key(homeOf(r, 0), homeOf(r, 1), homeOf(r, 2)));
        ++start[cellOf[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
    {
        std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
        for (std::uint32_t i = 0; i < n; ++i) members[next[cellOf[i]]++] = i;
    }
    std::vector<std::size_t> visited;
    for (std::uint32_t i = 0; i < n; ++i) {
        const Vec3 ri = sys.particles[i].positionAt(sys.now);
        const int home[3] = {homeOf(ri, 0), homeOf(ri, 1), homeOf(ri, 2)};
        // With fewer than 3 cells on a side, neighbouring offsets alias: visit each cell once.
        visited.clear();
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const std::size_t k = key(home[0] + dx, home[1] + dy, home[2] + dz);
                    if (std::find(visited.begin(), visited.end(), k) != visited.end()) continue;
                    visited.push_back(k);
                    for (std::uint32_t s = start[k]; s < start[k + 1]; ++s) {
                        const std::uint32_t j = members[s];
                        if (j <= i) continue;
                        Vec3 dr = ri - sys.particles[j].positionAt(sys.now), dv = Vec3::Zero();
                        sys.boundary->minimumImage(dr, dv, sys.now);
                        const double sigma = 0.5 * (sys.diameter(i) + sys.diameter(j));
                        const double depth = sigma - dr.norm();
                        if (depth > tolerance * sigma) found.push_back({i, j, depth});
                    }
                }
    }
    std::sort(found.begin(), found.end(), [](const Overlap& a, const Overlap& b) { return a.depth > b.depth; });
    if (found.size() > limit) found.resize(limit);
    return found;
}

std::vector<std::string> checkState(const System& sys, double overlapTolerance) {
    std::vector<std::string> problems;
    const Vec3 L = sys.boundary->length();
    for (std::uint32_t i = 0; i < sys.size(); ++i) {
        const Particle& p = sys.particles[i];
        for (int a = 0; a < 3; ++a) {
            if (!std::isfinite(p.r[a]) || !std::isfinite(p.v[a]))
                problems.push_back("<Particles>: particle " + std::to_string(i) + ": non-finite position or velocity");
            const double slack = 1e-9 * L[a];
            if (p.r[a] < -slack || p.r[a] > L[a] + slack)
                problems.push_back("<Particles>: particle " + std::to_string(i) + " is outside the box (" + "xyz"[a] +
                                   " = " + formatDouble(p.r[a]) + ", box length " + formatDouble(L[a]) + ")");
        }
    }
    for (const auto& o : findOverlaps(sys, overlapTolerance))
        problems.push_back("<Particles>: particles " + std::to_string(o.i) + " and " + std::to_string(o.j) +
                           " overlap by " + formatDouble(o.depth) + " (tolerance " + formatDouble(overlapTolerance) +
                           " of the contact distance)");
    return problems;
}

}  // namespace ricochet
