#include "test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace ricochet::test {

std::unique_ptr<System> lattice(int nx, int ny, int nz, double density, double alpha, std::uint64_t seed) {
    LatticeSpec spec;
    spec.cells = {nx, ny, nz};
    spec.density = density;
    spec.alpha = alpha;
    spec.seed = seed;
    return makeLatticeState(spec);
}

double minimumGap(const System& sys) {
    double best = INFINITY;
    const std::size_t n = sys.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 ri = sys.particles[i].positionAt(sys.now);
        for (std::size_t j = i + 1; j < n; ++j) {
            Vec3 dr = ri - sys.particles[j].positionAt(sys.now);
            Vec3 dv = Vec3::Zero();
            sys.boundary->minimumImage(dr, dv, sys.now);
            const double sigma = 0.5 * (sys.diameter(std::uint32_t(i)) + sys.diameter(std::uint32_t(j)));
            best = std::min(best, dr.norm() - sigma);
        }
    }
    return best;
}

double kineticEnergy(const System& sys) {
    double e = 0;
    for (const auto& p : sys.particles) e += 0.5 * sys.species[p.species].mass * p.v.squaredNorm();
    return e;
}

std::string temporaryDirectory(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("ricochet-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

}  // namespace ricochet::test
