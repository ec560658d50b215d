#include "test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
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

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("test: cannot read " + path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
    if (!out) throw std::runtime_error("test: cannot write " + path);
}

std::string firstDifference(const std::string& a, const std::string& b) {
    std::istringstream x(a), y(b);
    std::string l1, l2;
    for (int line = 1;; ++line) {
        const bool more1 = bool(std::getline(x, l1)), more2 = bool(std::getline(y, l2));
        if (!more1 && !more2) return a == b ? "identical" : "same lines, different line ends";
        if (!more1) l1 = "<end of text>";
        if (!more2) l2 = "<end of text>";
        if (!more1 || !more2 || l1 != l2)
            return "line " + std::to_string(line) + ": '" + l1.substr(0, 200) + "' vs '" + l2.substr(0, 200) + "'";
    }
}

void runAndExport(System& system, const StopCondition& stop) {
    Scheduler scheduler(system);
    scheduler.run(stop);
    scheduler.exportEvents();
}

Results runAndReport(System& system, const StopCondition& stop) {
    Scheduler scheduler(system);
    scheduler.run(stop);
    Results results;
    scheduler.report(results);
    return results;
}

StopCondition collisions(std::uint64_t n) {
    StopCondition stop;
    stop.collisions = n;
    return stop;
}

}  // namespace ricochet::test
