#include "task_runner.hpp"

#include "flat_json.hpp"
#include "process.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/internal/state_file.hpp"
#include "ricochet/stationarity.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sys/file.h>
#include <unistd.h>

namespace ricochet::sweep {

namespace fs = std::filesystem;

namespace {

std::string segmentName(std::size_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "segment-%04zu", k);
    return name;
}

/// An exclusive lock on the task folder while a worker runs it: a second worker (or a second sweep on the
/// same folder) cannot run it at the same time, and `--status` can tell running tasks from stopped ones.
class TaskLock {
public:
    explicit TaskLock(const std::string& dir) {
        fd_ = ::open((dir + "/lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        // File systems without flock (some cluster mounts) give ENOLCK/ENOSYS: run unlocked rather than not at all.
        held_ = fd_ >= 0 && (::flock(fd_, LOCK_EX | LOCK_NB) == 0 || errno != EWOULDBLOCK);
    }
    ~TaskLock() {
        if (fd_ >= 0) ::close(fd_);
    }
    bool held() const { return held_; }

private:
    int fd_ = -1;
    bool held_ = false;
};

bool isLocked(const std::string& dir) {
    const int fd = ::open((dir + "/lock").c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return false;
    const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    ::close(fd);
    return busy;
}

void appendLine(const std::string& path, const std::string& line) {
    std::ofstream out(path, std::ios::app);
    out << line << "\n";
}

/// Index of the last finished piece (0: only the initial state), or -1 if there is not even that.
long lastFinishedSegment(const std::string& dir, std::size_t total) {
    for (std::size_t k = total; k >= 1; --k)
        if (fs::exists(dir + "/" + segmentName(k) + ".json") && fs::exists(dir + "/" + segmentName(k) + ".xml.gz"))
            return long(k);
    return fs::exists(dir + "/" + segmentName(0) + ".xml.gz") ? 0 : -1;
}

/// Highest k of a "segment k done" line in the history, or -1.
long lastLoggedSegment(const std::string& history) {
    std::ifstream in(history);
    long last = -1;
    std::string line;
    while (std::getline(in, line)) {
        long k = 0;
        char rest = 0;
        if (std::sscanf(line.c_str(), "segment %ld done%c", &k, &rest) == 1) last = std::max(last, k);
    }
    return last;
}

/// A sweep killed between finishing a piece (its files renamed into place) and logging it leaves the history
/// one line short: the piece is done and will not run again, so its line is written now.
void logUnloggedSegments(const std::string& history, long finished) {
    const long logged = lastLoggedSegment(history);
    if (logged >= finished) return;
    appendLine(history, "stopped after segment " + std::to_string(finished) + " was finished, before it was logged:");
    for (long k = logged + 1; k <= finished; ++k) appendLine(history, "segment " + std::to_string(k) + " done");
}

std::string fmt(double x) { return formatDouble(x); }

/// Keys that add up over pieces; "last" keys describe the end; everything else is a run average.
bool addsUp(const std::string& key) {
    return key == "collisions" || key == "events" || key == "run_time" || key == "wall_time" || key == "blocks" ||
           key == "averaged_collisions" || key == "discarded_collisions" || key == "transient_collisions";
}
bool describesStart(const std::string& key) { return key == "window_start_time"; }
bool describesEnd(const std::string& key) {
    return key == "total_collisions" || key == "sim_time" || key == "particles";
}

/// The series the outputs judge for stationarity, which the production's piece means are judged on too.
constexpr const char* kJudgedKeys[] = {"temperature", "pressure"};

/// Whether the means of the production's pieces form a steady series (the shared judgement, each piece one
/// block): no start-up over the first pieces, no drift across them. A piece judges its own blocks, but a
/// slow change over many pieces shows only here. Too few pieces to judge: empty, and nothing is said.
std::string acrossPieces(const std::vector<FlatJson>& pieces) {
    std::vector<std::vector<double>> series;
    std::vector<std::string> names;
    for (const char* key : kJudgedKeys) {
        std::vector<double> values;
        for (const auto& p : pieces) {
            const double* v = p.number(key);
            if (v && std::isfinite(*v)) values.push_back(*v);
        }
        if (values.size() != pieces.size()) continue;
        series.push_back(values);
        names.push_back(key);
    }
    const StationarityOptions options;
    if (series.empty() || pieces.size() < options.minBlocks) return "";
    const JointStationarity joint = judgeStationarity(series, options);
    if (joint.steady(true)) return "";
    const std::string reason = joint.reason(names, true);
    return "the production's " + std::to_string(pieces.size()) +
           " pieces are not steady as a series: " + (reason.empty() ? "not judged" : reason);
}

/// The production pieces as one run: averages weighted by each piece's simulated time (exact for time
/// averages such as temperature, stresses and viscosities; ratios like Z to second order in the
/// piece-to-piece spread), errors combined as independent, counts summed. The run is judged as a whole: its
/// first piece judged its start-up, the later ones (run with --continues-production) only a drift of their
/// own, and the series of piece means must be steady too (acrossPieces). The task is steady if all that is;
/// a value an output withheld stays withheld.
FlatJson combinePieces(const std::vector<FlatJson>& pieces) {
    FlatJson out;
    double totalWeight = 0;
    std::vector<double> weight;
    for (const auto& p : pieces) {
        const double* w = p.number("run_time");
        weight.push_back(w ? *w : 1.0);
        totalWeight += weight.back();
    }
    for (const auto& [key, first] : pieces.front().numbers) {
        (void)first;
        if (key.size() > 4 && key.compare(key.size() - 4, 4, "_err") == 0) continue;  // with its value
        std::vector<double> values, errors;
        bool hasErrors = pieces.front().number(key + "_err") != nullptr;
        for (const auto& p : pieces) {
            const double* v = p.number(key);
            const double* e = p.number(key + "_err");
            values.push_back(v ? *v : NAN);
            errors.push_back(e ? *e : NAN);
        }
        double value = 0, variance = 0;
        if (addsUp(key)) {
            for (double v : values) value += v;
        } else if (describesEnd(key)) {
            value = values.back();
        } else if (describesStart(key)) {
            value = values.front();
        } else if (key == "steady_state" || key == "cooling") {
            const bool all = key == "steady_state";  // steady if all are; cooling if any is
            value = all ? 1 : 0;
            for (double v : values) value = all ? std::min(value, v) : std::max(value, v);
        } else {
            for (std::size_t k = 0; k < values.size(); ++k) {
                value += weight[k] * values[k] / totalWeight;
                variance += std::pow(weight[k] * errors[k] / totalWeight, 2);
            }
        }
        out.numbers.emplace_back(key, value);
        if (hasErrors) out.numbers.emplace_back(key + "_err", std::sqrt(variance));
    }
    const double* collisions = out.number("collisions");
    const double* wall = out.number("wall_time");
    for (auto& [key, value] : out.numbers)
        if (key == "collisions_per_second" && collisions && wall && *wall > 0) value = *collisions / *wall;
    for (const auto& p : pieces)
        for (const auto& [key, text] : p.texts)
            if (!out.text(key)) out.texts.emplace_back(key, text);
    if (const std::string unsteady = acrossPieces(pieces); !unsteady.empty()) {
        for (auto& [key, value] : out.numbers)
            if (key == "steady_state") value = 0;
        out.texts.emplace_back("production_warning", unsteady);
    }
    return out;
}

class TaskRun {
public:
    TaskRun(const TaskContext& context, const Task& task)
        : c_(context), task_(task), dir_(taskDirectory(context.outDir, task)), segments_(context.spec->segments()) {}

    /// Rewrites result.json of a finished task from its pieces (after a change of how pieces combine).
    bool recombine() {
        if (!fs::exists(dir_ + "/result.json")) return false;
        writeResult();
        return true;
    }

    Outcome run() {
        if (fs::exists(dir_ + "/result.json")) return {Outcome::AlreadyDone, ""};
        if (fs::exists(dir_ + "/failed.txt")) {
            if (!c_.retryFailed) return {Outcome::AlreadyFailed, lastLine(dir_ + "/failed.txt")};
        }
        fs::create_directories(dir_);
        TaskLock lock(dir_);
        if (!lock.held()) return {Outcome::Busy, "another worker holds " + dir_ + "/lock"};
        fs::remove(dir_ + "/failed.txt");
        removeStaleTemporaries(dir_ + "/");  // a worker killed during a save leaves <file>.tmp.<pid> behind
        long done = lastFinishedSegment(dir_, segments_.size());
        logUnloggedSegments(dir_ + "/history.log", done);
        appendLine(dir_ + "/history.log", done < 0 ? "start" : "resume after segment " + std::to_string(done));
        try {
            if (done < 0 && !initialState()) return stopped();
            for (std::size_t k = std::size_t(std::max(done, 0L)) + 1; k <= segments_.size(); ++k)
                if (!piece(k)) return stopped();
            writeResult();
        } catch (const std::exception& e) {
            return fail(e.what());
        }
        if (!failure_.empty()) return fail(failure_);
        appendLine(dir_ + "/history.log", "done");
        return {Outcome::Done, ""};
    }

private:
    std::string path(const std::string& name) const { return dir_ + "/" + name; }

    /// Runs one step; false if the sweep is stopping or the step failed (failure_ then says why).
    bool step(const std::vector<std::string>& argv, const std::string& what) {
        if (stopRequested()) return false;
        appendLine(path("log.txt"), "$ " + join(argv, " "));
        const ChildExit exit = runChild(argv, path("log.txt"));
        if (exit.ok()) return true;
        if (stopRequested()) return false;  // interrupted with the sweep: not the task's fault
        const std::string detail = lastLine(path("log.txt"));
        failure_ = what + ": " + exit.describe() + (detail.empty() ? "" : ": " + detail);
        return false;
    }

    /// argv of a child `ricochet COMMAND`, the sweep's plugin libraries first.
    std::vector<std::string> command(const std::string& name) const {
        std::vector<std::string> argv{c_.executable, name};
        for (const auto& library : c_.libraries) argv.insert(argv.end(), {"--load-plugin", library});
        return argv;
    }

    bool initialState() {
        const auto& p = task_.point;
        const std::string partial = path(segmentName(0) + ".partial.xml.gz");
        auto argv = command("init");
        if (p.dsmc()) argv.insert(argv.end(), {"--dsmc", "--samples", std::to_string(p.samples)});
        else argv.insert(argv.end(), {"--cells", p.cellsText()});
        argv.insert(argv.end(), {"--density", fmt(p.density), "--alpha", fmt(p.alpha), "--shear-rate", fmt(p.shearRate),
                                 "--seed", std::to_string(task_.seed), "-o", partial});
        if (c_.spec->temperature > 0) argv.insert(argv.end(), {"--temperature", fmt(c_.spec->temperature)});
        for (const auto& o : c_.spec->outputs) argv.insert(argv.end(), {"--add-output", o.commandLine()});
        if (!step(argv, "ricochet init")) return false;
        fs::rename(partial, path(segmentName(0) + ".xml.gz"));
        appendLine(path("history.log"), "segment 0 done");
        return true;
    }

    /// Piece k follows an earlier production piece: its start was judged already.
    bool continuesProduction(std::size_t k) const {
        if (!segments_[k - 1].production) return false;
        for (std::size_t j = 1; j < k; ++j)
            if (segments_[j - 1].production) return true;
        return false;
    }

    bool piece(std::size_t k) {
        const std::string from = path(segmentName(k - 1) + ".xml.gz"), stem = path(segmentName(k));
        const auto& s = segments_[k - 1];
        auto argv = command("run");
        argv.insert(argv.end(), {from, "--collisions", std::to_string(s.collisions), "-o", stem + ".partial.xml.gz",
                                 "--results", stem + ".partial.results.xml", "--summary", stem + ".partial.json", "-q",
                                 "--force"});  // a piece run again replaces the output files of its stopped attempt
        if (!c_.spec->onCollapse.empty()) argv.insert(argv.end(), {"--on-collapse", c_.spec->onCollapse});
        if (continuesProduction(k)) argv.push_back("--continues-production");
        if (!step(argv, "segment " + std::to_string(k) + " (ricochet run)")) return false;
        // State first, summary last: the summary's presence is what marks the piece finished.
        fs::rename(stem + ".partial.xml.gz", stem + ".xml.gz");
        fs::rename(stem + ".partial.results.xml", stem + ".results.xml");
        fs::rename(stem + ".partial.json", stem + ".json");
        appendLine(path("history.log"), "segment " + std::to_string(k) + " done");
        // Only the newest state is needed to go on; the first and the last are kept for inspection.
        if (k - 1 > 0) fs::remove(from);
        return true;
    }

    void writeResult() {
        std::vector<FlatJson> pieces;
        for (std::size_t k = 1; k <= segments_.size(); ++k)
            if (segments_[k - 1].production) pieces.push_back(readFlatJson(path(segmentName(k) + ".json")));
        FlatJson result = combinePieces(pieces);
        const auto& p = task_.point;
        result.texts.insert(
            result.texts.begin(),
            {{"task", task_.id}, {p.dsmc() ? "scene" : "cells", p.dsmc() ? p.sceneText() : p.cellsText()}});
        std::vector<std::pair<std::string, double>> identity{{"density", p.density},
                                                             {"alpha", p.alpha},
                                                             {"shear_rate", p.shearRate},
                                                             {"seed", double(task_.seed)},
                                                             {"production_segments", double(pieces.size())}};
        for (auto it = identity.rbegin(); it != identity.rend(); ++it)
            if (!result.number(it->first)) result.numbers.insert(result.numbers.begin(), *it);
        writeAtomically(path("result.json"), toJson(result));
    }

    Outcome stopped() {
        if (!failure_.empty()) return fail(failure_);
        appendLine(path("history.log"), "interrupted");
        return {Outcome::Interrupted, ""};
    }

    Outcome fail(const std::string& message) {
        writeAtomically(path("failed.txt"), message + "\n");
        appendLine(path("history.log"), "failed: " + message);
        return {Outcome::Failed, message};
    }

    const TaskContext& c_;
    const Task& task_;
    std::string dir_;
    std::vector<Segment> segments_;
    std::string failure_;
};

}  // namespace

std::string taskDirectory(const std::string& outDir, const Task& task) { return outDir + "/tasks/" + task.id; }

Outcome runTask(const TaskContext& context, const Task& task) { return TaskRun(context, task).run(); }

bool recombineTask(const TaskContext& context, const Task& task) { return TaskRun(context, task).recombine(); }

TaskStatus inspectTask(const SweepSpec& spec, const std::string& outDir, const Task& task) {
    const std::string dir = taskDirectory(outDir, task);
    TaskStatus s;
    s.segmentsTotal = spec.segments().size();
    const long done = lastFinishedSegment(dir, s.segmentsTotal);
    s.segmentsDone = done > 0 ? std::size_t(done) : 0;
    if (fs::exists(dir + "/result.json")) s.state = TaskState::Done;
    else if (fs::exists(dir + "/failed.txt")) s.state = TaskState::Failed, s.error = lastLine(dir + "/failed.txt");
    else if (isLocked(dir)) s.state = TaskState::Running;
    else if (done >= 0) s.state = TaskState::Partial;
    return s;
}

}  // namespace ricochet::sweep
