#pragma once
// Helpers shared by the unit and physics tests.
#include "generate.hpp"
#include "ricochet/scheduler.hpp"
#include "ricochet/state_file.hpp"
#include "ricochet/system.hpp"

#include <memory>
#include <string>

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
/// Collisions-only stop condition.
StopCondition collisions(std::uint64_t n);

}  // namespace ricochet::test
