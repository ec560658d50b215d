#include "coordinator.hpp"

#include "process.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <future>
#include <thread>
#include <unistd.h>

namespace ricochet::sweep {

namespace {

using Clock = std::chrono::steady_clock;

class LocalSlot : public WorkerSlot {
public:
    LocalSlot(const TaskContext& context, const std::vector<Task>& tasks) : context_(context), tasks_(tasks) {}
    bool ready() override { return !running_.valid(); }
    void start(std::size_t task) override {
        current_ = task;
        running_ = std::async(std::launch::async, [this, task] { return runTask(context_, tasks_[task]); });
    }
    std::optional<std::pair<std::size_t, Outcome>> poll() override {
        if (!running_.valid() || running_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return {};
        return std::make_pair(current_, running_.get());
    }

private:
    const TaskContext& context_;
    const std::vector<Task>& tasks_;
    std::size_t current_ = 0;
    std::future<Outcome> running_;
};

std::string duration(double s) {
    char text[32];
    if (!std::isfinite(s) || s < 0) return "?";
    if (s < 120) std::snprintf(text, sizeof text, "%.0fs", s);
    else if (s < 7200) std::snprintf(text, sizeof text, "%.0fmin", s / 60);
    else std::snprintf(text, sizeof text, "%.1fh", s / 3600);
    return text;
}

/// "sweep: 12/42 done, 2 running, 1 failed, ETA 5min" on stderr: rewritten in place on a terminal, a new
/// line every 10 s in a log.
class ProgressLine {
public:
    ProgressLine(std::size_t total, bool quiet) : total_(total), quiet_(quiet), terminal_(::isatty(fileno(stderr))) {}

    void show(std::size_t done, std::size_t running, std::size_t failed, std::size_t doneHere, bool force = false) {
        if (quiet_) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        const double sinceLast = std::chrono::duration<double>(Clock::now() - last_).count();
        if (!force && sinceLast < (terminal_ ? 1.0 : 10.0)) return;
        last_ = Clock::now();
        // Tasks finished in this run only: the ones found finished on disk cost nothing here.
        const std::size_t left = total_ - done - failed;
        const double eta = doneHere > 0 ? elapsed / double(doneHere) * double(left) : NAN;
        std::fprintf(stderr, "%ssweep: %zu/%zu done, %zu running, %zu failed, ETA %s   %s", terminal_ ? "\r" : "", done,
                     total_, running, failed, left == 0 ? "0s" : duration(eta).c_str(), terminal_ ? "" : "\n");
        std::fflush(stderr);
    }
    void end() {
        if (!quiet_ && terminal_) std::fputc('\n', stderr);
    }

private:
    std::size_t total_;
    bool quiet_, terminal_;
    Clock::time_point start_ = Clock::now(), last_ = Clock::now() - std::chrono::hours(1);
};

}  // namespace

std::unique_ptr<WorkerSlot> localSlot(const TaskContext& context, const std::vector<Task>& tasks) {
    return std::make_unique<LocalSlot>(context, tasks);
}

int coordinate(const TaskContext& context, const std::vector<Task>& tasks,
               std::vector<std::unique_ptr<WorkerSlot>>& slots, const SweepOptions& options) {
    std::deque<std::size_t> queue;
    std::size_t done = 0, failed = 0, doneHere = 0;
    // Tasks stopped part-way go first: they are the closest to finishing.
    for (std::size_t k = 0; k < tasks.size(); ++k) {
        const TaskStatus s = inspectTask(*context.spec, context.outDir, tasks[k]);
        if (s.state == TaskState::Done) ++done;
        else if (s.state == TaskState::Failed && !context.retryFailed) ++failed;
        else if (s.state == TaskState::Partial) queue.push_front(k);
        else queue.push_back(k);
    }
    std::vector<bool> busy(slots.size(), false);
    std::size_t running = 0;
    ProgressLine progress(tasks.size(), options.quiet);
    std::vector<std::string> failures;
    while (true) {
        if (stopRequested()) stopChildren();
        for (std::size_t s = 0; s < slots.size(); ++s) {
            if (!busy[s]) continue;
            auto finished = slots[s]->poll();
            if (!finished) continue;
            busy[s] = false;
            --running;
            const auto& [task, outcome] = *finished;
            if (outcome.kind == Outcome::Done) ++done, ++doneHere;
            else if (outcome.kind == Outcome::AlreadyDone) ++done;
            else if (outcome.kind == Outcome::Failed || outcome.kind == Outcome::AlreadyFailed) {
                ++failed;
                failures.push_back(tasks[task].id + ": " + outcome.message);
            }
            // Interrupted: kept for the next start. Busy: another process runs it; it is not ours to count.
        }
        if (!stopRequested())
            for (std::size_t s = 0; s < slots.size() && !queue.empty(); ++s)
                if (!busy[s] && slots[s]->ready()) {
                    slots[s]->start(queue.front());
                    queue.pop_front();
                    busy[s] = true;
                    ++running;
                }
        progress.show(done, running, failed, doneHere);
        if (running == 0 && (queue.empty() || stopRequested())) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    progress.show(done, running, failed, doneHere, true);
    progress.end();
    for (auto& slot : slots) slot->release();
    for (const auto& f : failures) std::fprintf(stderr, "ricochet sweep: task failed: %s\n", f.c_str());
    if (stopRequested()) {
        std::fprintf(stderr, "ricochet sweep: stopped; finished pieces are kept, run the same command to go on\n");
        return stopSignal() == SIGTERM ? 143 : 130;
    }
    return failed > 0 ? 1 : 0;
}

}  // namespace ricochet::sweep
