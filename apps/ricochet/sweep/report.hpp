#pragma once
// What a sweep folder holds: the status of every task, and the table (one row per state point).
#include "sweep_spec.hpp"

#include <ostream>
#include <string>

namespace ricochet::sweep {

/// Lists done/running/partial/pending/failed counts, then the failed tasks with their errors and the
/// unfinished ones with their progress. Returns 0.
int printStatus(const SweepSpec& spec, const std::string& outDir, std::ostream& out);

/// CSV: density, alpha, shear_rate, particles, runs (finished), failed; per key its mean over runs, the
/// standard error of that mean (<key>_sem, empty with one run) and the runs' own error estimates combined
/// (<key>_err); then <key>_reference (and _reference_sd) for keys with a reference column.
void printTable(const SweepSpec& spec, const std::string& outDir, std::ostream& out);

}  // namespace ricochet::sweep
