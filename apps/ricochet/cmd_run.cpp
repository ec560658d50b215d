// ricochet run: continue a state for a number of collisions or up to a simulated time.
#include "commands.hpp"
#include "options.hpp"
#include "run_driver.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/internal/output_sections.hpp"
#include "ricochet/results.hpp"
#include "ricochet/internal/state_file.hpp"
#include "ricochet/text_util.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sys/stat.h>
#include <unistd.h>

namespace ricochet::cli {

namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t gSignals = 0;
volatile std::sig_atomic_t gSignalNumber = 0;
/// The running system's stop channel, for the signal handler (set before the handlers are installed).
StopChannel* volatile gRunStop = nullptr;

void onSignal(int number) {
    // First signal: finish the current event, save the state and the results. Second: leave at once, saying so
    // (write(2) and unlink(2) only: async-signal-safe), without the temporary of a save in progress.
    if (gSignals > 0) {
        static const char message[] =
            "ricochet run: a second signal: stopped at once; what was not yet saved is not written (files already "
            "there are untouched)\n";
        removeTemporariesNow();
        [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof message - 1);
        _exit(kSecondSignal);
    }
    gSignals = 1;
    gSignalNumber = number;
    if (gRunStop) gRunStop->request();
}

/// Numbered snapshots <stem>.snapshot-<collisions>.xml.gz with matching partial results; keeps the last K
/// (0: all). Snapshots by time can come closer than one collision: the second of two at the same count is
/// <stem>.snapshot-<collisions>_2, and so on, so no snapshot takes the name of another and the one just
/// written is never the one pruned.
class Snapshots {
public:
    Snapshots(std::string stem, int keep) : stem_(std::move(stem)), keep_(keep) {}
    void write(RunDriver& driver, const Results& partial, std::uint64_t collisions) {
        repeat_ = collisions == lastCollisions_ ? repeat_ + 1 : 1;
        lastCollisions_ = collisions;
        const std::string base = name(collisions, repeat_);
        writeAtomically(base + ".results.xml", partial.toXml());
        driver.save(base + ".xml.gz");  // state last: a snapshot with a state always has its results
        written_.push_back(base);
        while (keep_ > 0 && written_.size() > std::size_t(keep_)) {
            std::remove((written_.front() + ".xml.gz").c_str());
            std::remove((written_.front() + ".results.xml").c_str());
            written_.erase(written_.begin());
        }
    }
    /// What every snapshot's name starts with.
    std::string prefix() const { return stem_ + ".snapshot-"; }

private:
    std::string name(std::uint64_t collisions, int repeat) const {
        char number[48];
        if (repeat > 1) std::snprintf(number, sizeof number, "%012llu_%d", (unsigned long long)collisions, repeat);
        else std::snprintf(number, sizeof number, "%012llu", (unsigned long long)collisions);
        return prefix() + number;
    }

    std::string stem_;
    int keep_;
    std::vector<std::string> written_;
    std::uint64_t lastCollisions_ = UINT64_MAX;
    int repeat_ = 0;
};

/// More collisions than this in one command is a mistake (10^15 take months at the fastest rates), and it
/// keeps every count below 2^63 even with --equilibrate added.
constexpr long long kMaxCollisions = 1'000'000'000'000'000LL;

/// Options that would make a run that cannot advance or end: a message naming the option and the value, or
/// nothing. `now` is the state's simulated time.
std::optional<std::string> refuseStalledRun(const po::variables_map& vm, double now) {
    if (vm.count("collisions") && vm["collisions"].as<Count>().value > kMaxCollisions)
        return "--collisions " + std::to_string(vm["collisions"].as<Count>().value) +
               ": more than 10^15 collisions in one run (run in pieces)";
    if (vm.count("time") && !std::isfinite(vm["time"].as<double>()))
        return "--time " + formatDouble(vm["time"].as<double>()) + ": must be a finite time";
    if (vm.count("keep") && vm["keep"].as<int>() < 1)
        return "--keep " + std::to_string(vm["keep"].as<int>()) +
               ": must be at least 1 (the newest snapshot is always kept)";
    if (vm.count("snapshot-every-time")) {
        const double every = vm["snapshot-every-time"].as<double>();
        if (!(every > 0) || !std::isfinite(every))
            return "--snapshot-every-time " + formatDouble(every) + ": must be a positive finite time";
        // The clock's resolution grows with the time: the interval must still move it at the run's end. A new
        // state's clock at 0 resolves anything, so the unit of time stands in for where the run will be soon:
        // an interval below its resolution (2.2e-16) would need ~10^16 snapshots per unit of time.
        const double end = vm.count("time") ? vm["time"].as<double>() : now;
        for (const double t : {now, end, 1.0})
            if (!(t + every > t))
                return "--snapshot-every-time " + formatDouble(every) +
                       ": too small to advance the clock at t = " + formatDouble(t) + " (its resolution there is " +
                       formatDouble(std::nextafter(t, INFINITY) - t) + ")";
    }
    return std::nullopt;
}

/// The snapshot time after `t`; a run that has grown past the time where the interval still moves the clock
/// fails rather than writing snapshots at one instant without end.
double nextSnapshotAfter(double t, double every) {
    if (!(t + every > t))
        throw RunError("--snapshot-every-time " + formatDouble(every) +
                       " no longer advances the clock at t = " + formatDouble(t));
    return t + every;
}

/// One file a run writes, with what names it in messages.
struct NamedOutput {
    std::string path;
    std::string what;  ///< "-o", "--results", "Trajectory file", ...
    bool append = false;
};

/// An existing target that is not a regular file (/dev/stdout, a pipe): written in place, and shared freely.
bool isDevice(const std::string& path) {
    std::error_code error;
    const auto status = fs::status(path, error);
    return !error && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

std::string canonical(const std::string& path) {
    std::error_code error;
    const fs::path resolved = fs::weakly_canonical(fs::absolute(path, error), error);
    // weakly_canonical leaves "sub/../x" as it is when x does not exist.
    return error ? path : resolved.lexically_normal().string();
}

/// Why the run's outputs cannot be written as asked, or nothing: an empty name; two outputs on one file;
/// an output other than -o on the input (-o on the input continues it in place); an existing file that a
/// plugin would write anew, without --force. Paths are compared in their canonical form (./a is a).
std::optional<std::string> checkOutputPaths(const std::string& input, const std::vector<NamedOutput>& outputs,
                                            bool force) {
    const std::string source = canonical(input);
    std::map<std::string, std::string> seen;  // canonical path -> what writes it
    for (const auto& o : outputs) {
        if (o.path.empty()) return o.what + " \"\": an output file name is empty";
        if (isDevice(o.path)) continue;
        const std::string path = canonical(o.path);
        if (o.what != "-o" && path == source)
            return o.what + " " + o.path + ": is the input state " + input + " (it would be destroyed)";
        const auto [it, fresh] = seen.emplace(path, o.what);
        if (!fresh)
            return o.what + " " + o.path + ": is also the file of " + it->second + " (one would destroy the other)";
    }
    if (!force)
        for (const auto& o : outputs)
            if (!o.append && o.what != "-o" && o.what != "--results" && o.what != "--summary" && fs::exists(o.path) &&
                !isDevice(o.path))
                return o.what + " " + o.path +
                       ": the file exists and this run would replace it; give --force to "
                       "replace it, or choose another name";
    return std::nullopt;
}

/// A SIGKILL during a save leaves <target>.tmp.<pid>: those of this run's targets whose writer is gone are
/// removed before it starts. `snapshotPrefix` covers every snapshot name.
void removeStaleTemporaries(const std::vector<std::string>& targets, const std::string& snapshotPrefix, bool quiet) {
    std::vector<std::string> prefixes{snapshotPrefix};
    for (const auto& target : targets) prefixes.push_back(target + ".tmp.");
    for (const auto& prefix : prefixes)
        for (const auto& removed : ricochet::removeStaleTemporaries(prefix))
            if (!quiet)
                std::fprintf(stderr, "ricochet run: removed %s, left by a process that is gone\n", removed.c_str());
}

/// Which part of the run the averages cover, and whether it was a steady state.
void printWindow(const Results& results) {
    const auto* steady = results.find("steady_state");
    const auto* averaged = results.find("averaged_collisions");
    if (!steady || !averaged) return;
    const auto* discarded = results.find("discarded_collisions");
    const auto* start = results.find("window_start_time");
    const auto* transient = results.find("transient_collisions");
    std::printf("  %-28s %s over %.0f collisions from t = %.4g", "steady_state", steady->values[0] > 0 ? "yes" : "NO",
                averaged->values[0], start ? start->values[0] : NAN);
    if (discarded && discarded->values[0] > 0)
        std::printf(" (start-up of %.0f collisions left out)", discarded->values[0]);
    else if (transient && transient->values[0] > 0 && steady->values[0] == 0)
        std::printf(" (includes a start-up of ~%.0f collisions: --equilibrate auto leaves it out)",
                    transient->values[0]);
    std::printf("\n");
}

/// The headline scalars the outputs marked (Results::markHeadline), each rounded to its error, then the
/// averaged window and the run's notes.
void printResults(const Results& results, const std::string& input, const RunDriver& driver, const std::string& path) {
    const double seconds = driver.wallSeconds();
    std::printf("%s: %llu collisions in %.3g s (%.3g Mcoll/s); results in %s\n", input.c_str(),
                (unsigned long long)driver.runCollisions(), seconds,
                seconds > 0 ? double(driver.runCollisions()) / seconds / 1e6 : 0.0, path.c_str());
    const auto headlines = results.headlines();
    std::map<std::string, int> uses;
    for (const auto* e : headlines) ++uses[e->name];
    for (const auto* e : headlines) {
        const std::string label = uses[e->name] > 1 ? e->section + "." + e->name : e->name;
        std::printf("  %-28s %s\n", label.c_str(),
                    formatWithError(e->values[0], e->errors.empty() ? NAN : e->errors[0]).c_str());
    }
    printWindow(results);
    for (const char* key : {"warning", "collapse", "failure", "stopped", "interrupted"})
        if (const auto* t = results.findText(key)) std::printf("  %s: %s\n", key, t->c_str());
    std::fflush(stdout);  // before any message on stderr, also when both go to one log file
}

/// Whether one of the files is the standard output (`--summary /dev/stdout`), which the table must not mix into.
bool writesToStdout(const std::vector<std::pair<std::string, std::string>>& files) {
    struct stat out;
    if (::fstat(fileno(stdout), &out) != 0) return false;
    for (const auto& file : files) {
        struct stat st;
        if (::stat(file.first.c_str(), &st) == 0 && st.st_dev == out.st_dev && st.st_ino == out.st_ino) return true;
    }
    return false;
}

std::string stem(const std::string& path) {
    for (const char* suffix : {".xml.gz", ".xml", ".gz"}) {
        std::string s(suffix);
        if (path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0)
            return path.substr(0, path.size() - s.size());
    }
    return path;
}

std::string humanSeconds(double s) {
    char buffer[64];
    if (!(s >= 0) || !std::isfinite(s)) return "?";
    if (s < 120) std::snprintf(buffer, sizeof buffer, "%.0fs", s);
    else if (s < 7200) std::snprintf(buffer, sizeof buffer, "%.0fmin", s / 60);
    else std::snprintf(buffer, sizeof buffer, "%.1fh", s / 3600);
    return buffer;
}

/// The progress line; `startTime` is the simulated time the run started from, for the ETA of a --time run.
void printProgress(const Progress& p, double startTime, bool terminal) {
    static double lastPrinted = -1e9;
    if (!terminal && p.wallSeconds - lastPrinted < 10) return;  // logs get a line every 10 s
    lastPrinted = p.wallSeconds;
    const double rate = p.wallSeconds > 0 ? double(p.collisions) / p.wallSeconds : 0;
    double fraction = NAN;
    if (p.target > 0) fraction = double(p.collisions) / double(p.target);
    if (std::isfinite(p.targetTime) && p.targetTime > startTime)  // whichever limit comes first
        fraction = std::fmax(std::isnan(fraction) ? 0 : fraction, (p.simTime - startTime) / (p.targetTime - startTime));
    if (fraction > 1) fraction = 1;
    std::string eta =
        std::isnan(fraction) || fraction <= 0 ? "?" : humanSeconds(p.wallSeconds * (1 - fraction) / fraction);
    std::fprintf(stderr, "%s%llu collisions%s  t = %.6g  %.3g Mcoll/s  ETA %s   %s", terminal ? "\r" : "",
                 (unsigned long long)p.collisions,
                 std::isnan(fraction) ? "" : (" (" + std::to_string(int(100 * fraction)) + "%)").c_str(), p.simTime,
                 rate / 1e6, eta.c_str(), terminal ? "" : "\n");
    std::fflush(stderr);
}

bool validCollapseRemedy(const std::string& remedy) {
    if (remedy == "stop" || remedy == "tc") return true;
    if (remedy.rfind("tc:", 0) != 0) return false;
    char* end = nullptr;
    const double fraction = std::strtod(remedy.c_str() + 3, &end);
    return *end == '\0' && end != remedy.c_str() + 3 && fraction > 0 && fraction <= 1;
}

/// --equilibrate N (a positive count) or auto; false after saying what is wrong.
bool parseEquilibrate(const std::string& text, std::uint64_t& collisions, StartUp& startUp) {
    if (text == "auto") {
        startUp = StartUp::Discarded;
        return true;
    }
    char* end = nullptr;
    const double n = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !(n >= 1) || n > double(kMaxCollisions) || n != std::floor(n)) {
        std::fprintf(stderr,
                     "ricochet run: --equilibrate %s: give a positive number of collisions up to 10^15, or auto\n",
                     text.c_str());
        return false;
    }
    collisions = std::uint64_t(n);
    return true;
}

/// What the command line asks of the run, read and checked against the state.
struct RunRequest {
    std::string input, output, resultsPath, summaryPath;  ///< summaryPath empty: no summary
    StopCondition stop;
    std::uint64_t equilibration = 0;    ///< --equilibrate N
    std::uint64_t everyCollisions = 0;  ///< snapshots; 0: none by collisions
    double everyTime = 0;               ///< snapshots; 0: none by time
    int keep = 0;
    bool quiet = false;
};

/// The options of `run`, parsed; a status to leave with where they say so (--help) or are wrong.
std::optional<int> parseRunOptions(const std::vector<std::string>& args, po::variables_map& vm) {
    po::options_description options("options");
    options.add_options()("help,h", "show this help")("input", po::value<std::string>()->required(),
                                                      "state file to continue (positional)")(
        "collisions,n", po::value<Count>(), "stop after this many collisions (1e6 notation accepted)")(
        "time,t", po::value<double>(),
        "stop at this simulated time (absolute: the state's clock goes on from its saved time)")(
        "duration,d", po::value<double>(), "stop after this much simulated time from the state's time (relative)")(
        "output,o", po::value<std::string>(), "write the final state here")(
        "results,r", po::value<std::string>(), "results file (XML); default: <output or input>.results.xml")(
        "summary,s", po::value<std::string>(), "also write the results as flat JSON")(
        "seed", po::value<long long>(), "reseed the random generator stored in the state")(
        "add-output", po::value<std::vector<std::string>>()->composing(),
        "add an output plugin TYPE[:name=value,...] (repeatable; saved with the state)")(
        "equilibrate", po::value<std::string>(),
        "N: first run N collisions, then reset every output's statistics (not counted in --collisions); "
        "auto: the outputs that average detect the start-up transient and leave it out of their averages")(
        "continues-production",
        "the state continues a production whose start was judged steady already (a sweep's later pieces): an "
        "apparent start-up is a fluctuation of that state, averaged and not held against it; a drift still is")(
        "on-collapse", po::value<std::string>(),
        "stop (the default): a detected inelastic collapse stops the run; tc[:FRACTION]: the TC model is switched "
        "on with tc = FRACTION mean free times (default 1e-4) and the run goes on")(
        "snapshot-every-collisions", po::value<Count>(),
        "write a numbered state and partial results every N collisions")("snapshot-every-time", po::value<double>(),
                                                                         "... and/or every T of simulated time")(
        "keep", po::value<int>(), "keep only the last K snapshots (K >= 1)")(
        "force", "let outputs (CSV files, a trajectory) replace existing files of theirs")(
        "quiet,q", "no progress line and no notes (the results table is still printed)");
    po::positional_options_description positional;
    positional.add("input", 1);
    if (auto status = parseOptions("run", "STATE [options]", options, positional, args, vm)) return status;
    if (!vm.count("collisions") && !vm.count("time") && !vm.count("duration")) {
        std::fprintf(stderr,
                     "ricochet run: give --collisions N, --time T or --duration D (try 'ricochet run --help')\n");
        return kUsage;
    }
    if (vm.count("time") && vm.count("duration")) {
        std::fprintf(stderr, "ricochet run: give --time (absolute) or --duration (relative), not both\n");
        return kUsage;
    }
    if (vm.count("continues-production") && vm.count("equilibrate")) {
        std::fprintf(stderr,
                     "ricochet run: --continues-production and --equilibrate exclude each other: a "
                     "continued production has no start-up to run or leave out\n");
        return kUsage;
    }
    if (vm.count("on-collapse") && !validCollapseRemedy(vm["on-collapse"].as<std::string>())) {
        std::fprintf(stderr, "ricochet run: --on-collapse %s: give stop, tc, or tc:FRACTION with 0 < FRACTION <= 1\n",
                     vm["on-collapse"].as<std::string>().c_str());
        return kUsage;
    }
    return std::nullopt;
}

/// Reads the limits and the other options that need the state into `request`, and applies --seed and
/// --add-output to the run; a status to leave with where an option is wrong.
std::optional<int> prepareRun(const po::variables_map& vm, RunDriver& driver, RunRequest& request) {
    const System& system = driver.system();
    if (auto refusal = refuseStalledRun(vm, system.simTime())) {
        std::fprintf(stderr, "ricochet run: %s\n", refusal->c_str());
        return kUsage;
    }
    if (vm.count("equilibrate") &&
        !parseEquilibrate(vm["equilibrate"].as<std::string>(), request.equilibration, request.stop.startUp))
        return kUsage;
    if (vm.count("continues-production")) request.stop.startUp = StartUp::Continued;
    for (const char* name : {"collisions", "snapshot-every-collisions"})
        if (vm.count(name) && vm[name].as<Count>().value < 1) {
            std::fprintf(stderr, "ricochet run: --%s %lld: must be positive\n", name, vm[name].as<Count>().value);
            return kUsage;
        }
    if (vm.count("seed") && vm["seed"].as<long long>() < 0) {
        std::fprintf(stderr, "ricochet run: --seed %lld: must be non-negative\n", vm["seed"].as<long long>());
        return kUsage;
    }
    if (vm.count("seed")) driver.reseed(std::uint64_t(vm["seed"].as<long long>()));
    if (vm.count("add-output"))
        for (const auto& spec : vm["add-output"].as<std::vector<std::string>>()) driver.addOutput(spec);
    StopCondition& stop = request.stop;
    if (vm.count("collisions")) stop.collisions = std::uint64_t(vm["collisions"].as<Count>().value);
    if (vm.count("duration")) {
        const double duration = vm["duration"].as<double>();
        if (!(duration > 0) || !std::isfinite(duration)) {
            std::fprintf(stderr, "ricochet run: --duration %s: must be a positive finite time\n",
                         formatDouble(duration).c_str());
            return kUsage;
        }
        stop.time = system.simTime() + duration;
        if (!(stop.time > system.simTime())) {
            std::fprintf(stderr, "ricochet run: --duration %s: too small to advance the clock at the state's time %s\n",
                         formatDouble(duration).c_str(), formatDouble(system.simTime()).c_str());
            return kUsage;
        }
    }
    if (vm.count("time")) {
        stop.time = vm["time"].as<double>();
        if (!(stop.time > system.simTime())) {
            std::fprintf(stderr,
                         "ricochet run: --time %s is not after the state's time %s (--time is absolute; "
                         "--duration %s would run that long from now)\n",
                         formatDouble(stop.time).c_str(), formatDouble(system.simTime()).c_str(),
                         formatDouble(stop.time).c_str());
            return kUsage;
        }
    }
    request.everyCollisions =
        vm.count("snapshot-every-collisions") ? std::uint64_t(vm["snapshot-every-collisions"].as<Count>().value) : 0;
    request.everyTime = vm.count("snapshot-every-time") ? vm["snapshot-every-time"].as<double>() : 0;
    request.keep = vm.count("keep") ? vm["keep"].as<int>() : 0;
    return std::nullopt;
}

/// Every file the run will write, checked before it starts (names, clashes, files it would replace, folders
/// that are writable), and the temporaries of its dead predecessors removed; a status where one is refused.
std::optional<int> checkFiles(const po::variables_map& vm, RunDriver& driver, const RunRequest& request) {
    std::vector<NamedOutput> outputs{{request.resultsPath, "--results"}};
    if (vm.count("output")) outputs.insert(outputs.begin(), {request.output, "-o"});  // an empty name is refused
    if (vm.count("summary")) outputs.push_back({request.summaryPath, "--summary"});
    const auto slash = request.resultsPath.rfind('/');
    driver.system().resultsFolder = slash == std::string::npos ? "" : request.resultsPath.substr(0, slash + 1);
    for (auto& file : driver.plannedFiles()) outputs.push_back({file.path, file.what, file.append});
    if (auto refusal = checkOutputPaths(request.input, outputs, vm.count("force") > 0)) {
        std::fprintf(stderr, "ricochet run: %s\n", refusal->c_str());
        return kUsage;
    }
    // Every output must be writable before the run starts, not found unwritable at its end.
    for (const auto& o : outputs) checkWritable(o.path);
    std::vector<std::string> targets{stem(request.input) + ".interrupted.xml.gz"};
    for (const auto& o : outputs) targets.push_back(o.path);
    removeStaleTemporaries(
        targets, Snapshots(stem(request.output.empty() ? request.input : request.output), 0).prefix(), request.quiet);
    return std::nullopt;
}

/// The run to its limits, in chunks that end at each snapshot (stopping and going on changes nothing, so
/// every snapshot is exactly the state an uninterrupted run passes through). Returns why it failed, or "".
std::string runToLimits(RunDriver& driver, const RunRequest& request,
                        const std::function<void(const Progress&)>& progress) {
    const System& system = driver.system();
    Snapshots snapshots(stem(request.output.empty() ? request.input : request.output), request.keep);
    StopCondition stop = request.stop;
    try {
        if (request.equilibration > 0) {
            driver.equilibrate(request.equilibration, stop, progress);
            if (stop.collisions != UINT64_MAX) stop.collisions += request.equilibration;
        }
        double nextSnapshotTime = request.everyTime > 0 ? system.simTime() + request.everyTime : INFINITY;
        while (true) {
            StopCondition chunk = stop;
            const std::uint64_t done = driver.runCollisions();
            chunk.collisions = stop.collisions == UINT64_MAX ? UINT64_MAX : stop.collisions - done;
            if (request.everyCollisions > 0)
                chunk.collisions = std::min(chunk.collisions, request.everyCollisions - done % request.everyCollisions);
            chunk.time = std::min(stop.time, nextSnapshotTime);
            driver.run(chunk, progress);
            const bool finished = driver.runCollisions() >= stop.collisions || system.simTime() >= stop.time;
            if (system.stop.requested() || finished) return "";
            if (system.simTime() >= nextSnapshotTime)
                nextSnapshotTime = nextSnapshotAfter(nextSnapshotTime, request.everyTime);
            snapshots.write(driver, driver.results(), driver.runCollisions());
        }
    } catch (const RunError& e) {
        return e.what();
    } catch (const InputError& e) {  // a snapshot could not be written: stop, and save the state as for a failure
        return e.what();
    }
}

/// After the run: the state saved (to -o, or beside the input if the run stopped early), the results written
/// and printed, and the exit status.
int finishRun(RunDriver& driver, const RunRequest& request, std::string failure) {
    // A plugin that found the run cannot meaningfully go on (inelastic collapse) stopped it after a complete
    // event: the state is consistent and is saved for inspection like an interrupted one.
    const std::string diagnosis = driver.diagnosis();
    std::string statePath = request.output;
    if (statePath.empty() && (gSignals || !failure.empty() || !diagnosis.empty()))
        statePath = stem(request.input) + ".interrupted.xml.gz";
    try {
        if (!statePath.empty()) driver.save(statePath);
    } catch (const RunError& e) {  // a state the loader would refuse: kept beside, the good file untouched
        if (failure.empty()) failure = diagnosis;
        failure += (failure.empty() ? "" : "; ") + std::string(e.what());
        statePath.clear();
    }
    Results results = driver.results(failure);
    if (gSignals)
        results.text("run", "interrupted",
                     "stopped by signal after " + std::to_string(driver.runCollisions()) + " collisions");
    // Results and summary together: if either cannot be written, neither replaces its old file.
    std::vector<std::pair<std::string, std::string>> reports{{request.resultsPath, results.toXml()}};
    if (!request.summaryPath.empty()) reports.emplace_back(request.summaryPath, results.toJson());
    writeAtomically(reports);
    // Only now: a second signal during the saves above must still find the handler (message, no temporary).
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!writesToStdout(reports)) printResults(results, request.input, driver, request.resultsPath);
    if (!failure.empty()) {
        std::fprintf(stderr, "ricochet run: run failed: %s%s\n", failure.c_str(),
                     statePath.empty() ? "" : ("; the state at failure is in " + statePath).c_str());
        return kRunFailed;
    }
    if (!diagnosis.empty() && !gSignals) {
        std::fprintf(stderr, "ricochet run: stopped after %llu collisions: %s; state in %s, results in %s\n",
                     (unsigned long long)driver.runCollisions(), diagnosis.c_str(), statePath.c_str(),
                     request.resultsPath.c_str());
        return kStoppedByPlugin;
    }
    if (gSignals) {
        std::fprintf(stderr, "ricochet run: interrupted; state in %s, results in %s\n", statePath.c_str(),
                     request.resultsPath.c_str());
        return gSignalNumber == SIGTERM ? kTerminated : kInterrupted;
    }
    return kOk;
}

}  // namespace

int run(const std::vector<std::string>& args) {
    po::variables_map vm;
    if (auto status = parseRunOptions(args, vm)) return *status;
    RunRequest request;
    request.input = vm["input"].as<std::string>();
    request.output = vm.count("output") ? vm["output"].as<std::string>() : "";
    request.resultsPath = vm.count("results")
                              ? vm["results"].as<std::string>()
                              : stem(request.output.empty() ? request.input : request.output) + ".results.xml";
    request.summaryPath = vm.count("summary") ? vm["summary"].as<std::string>() : "";
    request.quiet = vm.count("quiet") > 0;
    RunDriver driver =
        RunDriver::fromFile(request.input, vm.count("on-collapse") ? vm["on-collapse"].as<std::string>() : "");
    if (auto status = prepareRun(vm, driver, request)) return *status;
    if (auto status = checkFiles(vm, driver, request)) return *status;

    driver.start();
    gRunStop = &driver.system().stop;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    if (!vm.count("output") && !request.quiet)
        std::fprintf(stderr,
                     "ricochet run: note: no -o, so the final state is not saved (give -o FILE to continue "
                     "from it later)\n");
    const bool terminal = ::isatty(fileno(stderr));
    const double startTime = driver.system().simTime();
    const auto progress = request.quiet
                              ? std::function<void(const Progress&)>{}
                              : [terminal, startTime](const Progress& p) { printProgress(p, startTime, terminal); };
    std::string failure = runToLimits(driver, request, progress);
    if (!request.quiet && terminal) std::fputc('\n', stderr);
    return finishRun(driver, request, std::move(failure));
}

}  // namespace ricochet::cli
