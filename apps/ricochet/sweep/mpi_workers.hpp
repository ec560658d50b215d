#pragma once
// The sweep on MPI: rank 0 coordinates (and runs tasks itself with --jobs local workers); every other rank
// asks rank 0 for a task, runs it, reports, and asks again. Only the task index travels: every rank reads
// the same sweep file and writes its task's files to the shared output folder itself.
#include "coordinator.hpp"

#include <functional>

namespace ricochet::sweep {

/// True when a launcher (mpirun, srun) started this process as one of several ranks.
bool launchedAsMpiRanks();
/// Whether this program was built with MPI (-DRICOCHET_MPI=ON).
bool builtWithMpi();

/// Runs the sweep across the ranks. `prepare` runs on rank 0 before any task (folder, lock); a non-zero
/// status from it aborts every rank with that status.
int runOnMpiRanks(const TaskContext& context, const std::vector<Task>& tasks, int localJobs,
                  const SweepOptions& options, const std::function<int()>& prepare);

}  // namespace ricochet::sweep
