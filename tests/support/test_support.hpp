#pragma once
// Helpers shared by the unit and physics tests.
#include "ricochet/generate/lattice.hpp"
#include "ricochet/internal/scheduler.hpp"
#include "ricochet/internal/state_file.hpp"
#include "ricochet/results.hpp"
#include "ricochet/system.hpp"

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace ricochet::test {

/// FCC start with the default plugins (Periodic, Newtonian, HardSphere, CellList, Thermo).
std::unique_ptr<System> lattice(int nx, int ny, int nz, double density, double alpha = 1.0, std::uint64_t seed = 1);
/// Smallest pair distance minus the contact distance (negative = overlap), by brute force over all pairs,
/// with particles streamed (virtually) to the current time.
double minimumGap(const System& system);
/// Total kinetic energy at the current time.
double kineticEnergy(const System& system);
/// A fresh temporary directory for a test.
std::string temporaryDirectory(const std::string& name);

/// Whole file as bytes (no decompression); empty string and a failed check if it cannot be read.
std::string readFile(const std::string& path);
/// Writes bytes as they are (no compression, not atomic): for fixtures and deliberately broken files.
void writeFile(const std::string& path, const std::string& bytes);
/// "identical", or the first line where two texts differ (both shown, cut to 200 characters).
std::string firstDifference(const std::string& a, const std::string& b);
/// Runs a scheduler on `system` until `stop`, then writes its pending events back (ready to save).
void runAndExport(System& system, const StopCondition& stop);
/// Runs a scheduler on `system` until `stop` and returns what its outputs report.
Results runAndReport(System& system, const StopCondition& stop);
/// Collisions-only stop condition.
StopCondition collisions(std::uint64_t n);

/// Sets an environment variable (RICOCHET_SIMD, RICOCHET_SPREAD_PREFETCHES) for the object's lifetime.
struct ScopedEnv {
    std::string name;
    ScopedEnv(std::string n, const std::string& value) : name(std::move(n)) { setenv(name.c_str(), value.c_str(), 1); }
    ~ScopedEnv() { unsetenv(name.c_str()); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;
};

/// Runs make()'s system in pieces of the given numbers of collisions, each saved to dir/name.K.xml and the next
/// loaded from it; returns the last file's bytes, to compare with a run in one piece.
template <class Make>
std::string runInPieces(const std::string& dir, Make make, const std::vector<std::uint64_t>& pieces,
                        const std::string& name) {
    auto sys = make();
    std::string path;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        runAndExport(*sys, collisions(pieces[k]));
        path = dir + "/" + name + "." + std::to_string(k) + ".xml";
        saveState(*sys, path);
        if (k + 1 < pieces.size()) sys = loadState(path);
    }
    return readFile(path);
}

}  // namespace ricochet::test
