#pragma once
// One task of a sweep, on disk in <out>/tasks/<id>/:
//   segment-0000.xml.gz             the initial state (`ricochet init`)
//   segment-K.xml.gz, segment-K.json  after piece K (`ricochet run`, its summary), K = 1..segments
//   result.json                     the production pieces combined: the task is finished
//   failed.txt                      why it failed (the task is not retried unless asked)
//   history.log                     one line per finished step; log.txt the programs' output
// A piece's files appear (by rename) only once its run has succeeded, so a killed task resumes from the
// last finished piece and repeats nothing that was counted.
#include "sweep_spec.hpp"

#include <string>
#include <vector>

namespace ricochet::sweep {

struct Outcome {
    enum Kind { Done, Failed, Interrupted, AlreadyDone, AlreadyFailed, Busy } kind = Done;
    std::string message;
};

struct TaskContext {
    const SweepSpec* spec = nullptr;
    std::string outDir;
    std::string executable;  ///< the ricochet program to spawn
    bool retryFailed = false;
    std::vector<std::string> libraries;  ///< absolute paths, given to every child as --load-plugin
};

Outcome runTask(const TaskContext& context, const Task& task);
/// Rewrites a finished task's result.json from its pieces; false if the task is not finished.
bool recombineTask(const TaskContext& context, const Task& task);

enum class TaskState { Pending, Partial, Running, Done, Failed };
struct TaskStatus {
    TaskState state = TaskState::Pending;
    std::size_t segmentsDone = 0, segmentsTotal = 0;
    std::string error;
};
TaskStatus inspectTask(const SweepSpec& spec, const std::string& outDir, const Task& task);

std::string taskDirectory(const std::string& outDir, const Task& task);

}  // namespace ricochet::sweep
