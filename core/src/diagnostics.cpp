#include "ricochet/diagnostics.hpp"

#include "ricochet/text_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace ricochet {

std::vector<Overlap> findOverlaps(const System& sys, double tolerance, std::size_t limit) {
    std::vector<Overlap> found;
    const std::size_t n = sys.size();
    if (n < 2) return found;
    const Vec3 L = sys.boundary->length();
    const double reach = sys.maxDiameter();
    int cells[3];
    for (int a = 0; a < 3; ++a) cells[a] = std::max(1, std::min(int(L[a] / reach), 1 << 10));
    std::vector<Vec3> r(n);
    std::unordered_map<long long, std::vector<std::uint32_t>> grid;
    auto key = [&](int x, int y, int z) {
        x = (x % cells[0] + cells[0]) % cells[0];
        y = (y % cells[1] + cells[1]) % cells[1];
        z = (z % cells[2] + cells[2]) % cells[2];
        return (long long)x + cells[0] * ((long long)y + cells[1] * (long long)z);
    };
    std::vector<std::array<int, 3>> home(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        r[i] = sys.particles[i].positionAt(sys.now);
        for (int a = 0; a < 3; ++a) {
            double x = r[i][a] - std::floor(r[i][a] / L[a]) * L[a];
            home[i][a] = std::min(int(x / L[a] * cells[a]), cells[a] - 1);
        }
        grid[key(home[i][0], home[i][1], home[i][2])].push_back(i);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        // With fewer than 3 cells on a side, neighbouring offsets alias: visit each cell once.
        std::vector<long long> visited;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    long long k = key(home[i][0] + dx, home[i][1] + dy, home[i][2] + dz);
                    if (std::find(visited.begin(), visited.end(), k) != visited.end()) continue;
                    visited.push_back(k);
                    auto it = grid.find(k);
                    if (it == grid.end()) continue;
                    for (std::uint32_t j : it->second) {
                        if (j <= i) continue;
                        Vec3 dr = r[i] - r[j], dv = Vec3::Zero();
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
