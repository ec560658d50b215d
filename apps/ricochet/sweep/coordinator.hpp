#pragma once
// Hands the tasks of a sweep to workers as they become free (state points differ in cost by large
// factors, so a fixed split would leave workers idle), shows progress, and stops cleanly on a signal.
#include "task_runner.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace ricochet::sweep {

/// A worker the coordinator can give one task at a time: a local thread, or a remote MPI rank.
class WorkerSlot {
public:
    virtual ~WorkerSlot() = default;
    /// Ready for a task (a remote rank is ready once it has said hello).
    virtual bool ready() = 0;
    virtual void start(std::size_t task) = 0;
    /// The finished task and its outcome, if the current one has finished.
    virtual std::optional<std::pair<std::size_t, Outcome>> poll() = 0;
    /// No more tasks: let the worker leave.
    virtual void release() {}
};

/// A local worker thread: each task step is a child process.
std::unique_ptr<WorkerSlot> localSlot(const TaskContext& context, const std::vector<Task>& tasks);

struct SweepOptions {
    bool quiet = false;
};

/// Runs every task not yet finished (or failed) on the slots. Exit status: 0 all done, 1 some failed,
/// 130/143 stopped by SIGINT/SIGTERM (finished pieces are kept; a restart goes on from them).
int coordinate(const TaskContext& context, const std::vector<Task>& tasks,
               std::vector<std::unique_ptr<WorkerSlot>>& slots, const SweepOptions& options);

}  // namespace ricochet::sweep
