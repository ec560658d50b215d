// ricochet run: continue a state for a number of collisions or up to a simulated time.
#include "commands.hpp"
#include "generate.hpp"
#include "options.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/results.hpp"
#include "ricochet/scheduler.hpp"
#include "ricochet/state_file.hpp"
#include "ricochet/text_util.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace ricochet::cli {

namespace {

volatile std::sig_atomic_t gSignals = 0;
volatile std::sig_atomic_t gSignalNumber = 0;

void onSignal(int number) {
    // First signal: finish the current event, save the state and the results. Second: leave at once.
    if (gSignals > 0) _exit(kInterrupted);
    gSignals = 1;
    gSignalNumber = number;
    Scheduler::requestStop();
}

/// Numbered snapshots <stem>.snapshot-<collisions>.xml.gz with matching partial results; keeps the last K.
class Snapshots {
public:
    Snapshots(std::string stem, int keep) : stem_(std::move(stem)), keep_(keep) {}
    void write(const System& system, const Results& partial, std::uint64_t collisions) {
        char number[32];
        std::snprintf(number, sizeof number, "%012llu", (unsigned long long)collisions);
        const std::string base = stem_ + ".snapshot-" + number;
        writeAtomically(base + ".results.xml", partial.toXml());
        saveState(system, base + ".xml.gz");  // state last: a snapshot with a state always has its results
        written_.push_back(base);
        while (keep_ > 0 && int(written_.size()) > keep_) {
            std::remove((written_.front() + ".xml.gz").c_str());
            std::remove((written_.front() + ".results.xml").c_str());
            written_.erase(written_.begin());
        }
    }

private:
    std::string stem_;
    int keep_;
    std::vector<std::string> written_;
};

/// The scheduler of a loaded state; what stops it starting (e.g. a box too small for its cells) names the file.
Scheduler startScheduler(System& system, const std::string& input) {
    try {
        return Scheduler(system);
    } catch (const InputError& e) {
        throw InputError(input + ": " + e.what());
    }
}

void printResults(const Results& results, const std::string& input, const Scheduler& scheduler, const std::string& path) {
    std::printf("%s: %llu collisions in %.3g s (%.3g Mcoll/s); results in %s\n", input.c_str(),
                (unsigned long long)scheduler.runCollisions(), scheduler.wallSeconds(),
                scheduler.wallSeconds() > 0 ? double(scheduler.runCollisions()) / scheduler.wallSeconds() / 1e6 : 0.0,
                path.c_str());
    for (const char* key : {"temperature", "pressure", "compressibility_factor", "v2_ratio_yx", "v2_ratio_zx",
                            "viscosity_stress", "viscosity_dissipation", "normal_stress_in_plane",
                            "normal_stress_out_of_plane", "mean_free_time", "mean_free_path"})
        if (const auto* e = results.find(key))
            std::printf("  %-28s %.6g%s\n", key, e->values[0],
                        e->errors.empty() || std::isnan(e->errors[0]) ? "" : (" +- " + formatDouble(e->errors[0])).c_str());
    for (const char* key : {"warning", "failure", "stopped", "interrupted"})
        if (const auto* t = results.findText(key)) std::printf("  %s: %s\n", key, t->c_str());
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

void printProgress(const Progress& p, bool terminal) {
    static double lastPrinted = -1e9;
    if (!terminal && p.wallSeconds - lastPrinted < 10) return;  // logs get a line every 10 s
    lastPrinted = p.wallSeconds;
    const double rate = p.wallSeconds > 0 ? double(p.collisions) / p.wallSeconds : 0;
    double fraction = NAN;
    if (p.target > 0) fraction = double(p.collisions) / double(p.target);
    std::string eta = std::isnan(fraction) || fraction <= 0 ? "?" : humanSeconds(p.wallSeconds * (1 - fraction) / fraction);
    std::fprintf(stderr, "%s%llu collisions%s  t = %.6g  %.3g Mcoll/s  ETA %s   %s", terminal ? "\r" : "",
                 (unsigned long long)p.collisions,
                 std::isnan(fraction) ? "" : (" (" + std::to_string(int(100 * fraction)) + "%)").c_str(), p.simTime,
                 rate / 1e6, eta.c_str(), terminal ? "" : "\n");
    std::fflush(stderr);
}

/// --equilibrate: the first collisions run as usual, then every output's statistics are reset (the
/// Output::onReset hook), so averages cover only what follows. The state itself goes on as in one run.
void equilibrate(Scheduler& scheduler, System& system, std::uint64_t collisions, double stopTime,
                 const std::function<void(const Progress&)>& progress) {
    StopCondition first;
    first.collisions = collisions;
    first.time = stopTime;
    scheduler.run(first, progress);
    for (auto& output : system.outputs) output->onReset();
}

}  // namespace

int run(const std::vector<std::string>& args) {
    po::options_description options("options");
    options.add_options()
        ("help,h", "show this help")
        ("input", po::value<std::string>()->required(), "state file to continue (positional)")
        ("collisions,n", po::value<long long>(), "stop after this many collisions")
        ("time,t", po::value<double>(), "stop at this simulated time (absolute)")
        ("output,o", po::value<std::string>(), "write the final state here")
        ("results,r", po::value<std::string>(), "results file (XML); default: <output or input>.results.xml")
        ("summary,s", po::value<std::string>(), "also write the results as flat JSON")
        ("seed", po::value<long long>(), "reseed the random generator stored in the state")
        ("add-output", po::value<std::vector<std::string>>()->composing(),
         "add an output plugin TYPE[:name=value,...] (repeatable; saved with the state)")
        ("equilibrate", po::value<long long>(),
         "first run N collisions, then reset every output's statistics (not counted in --collisions)")
        ("snapshot-every-collisions", po::value<long long>(), "write a numbered state and partial results every N collisions")
        ("snapshot-every-time", po::value<double>(), "... and/or every T of simulated time")
        ("keep", po::value<int>(), "keep only the last K snapshots")
        ("quiet,q", "no progress line");
    po::positional_options_description positional;
    positional.add("input", 1);
    po::variables_map vm;
    if (auto status = parseOptions("run", "STATE [options]", options, positional, args, vm)) return *status;
    if (!vm.count("collisions") && !vm.count("time")) {
        std::fprintf(stderr, "ricochet run: give --collisions N or --time T (try 'ricochet run --help')\n");
        return kUsage;
    }
    const std::string input = vm["input"].as<std::string>();
    std::unique_ptr<System> system = loadState(input);
    for (const char* name : {"collisions", "seed", "snapshot-every-collisions", "equilibrate"})
        if (vm.count(name) && vm[name].as<long long>() < (std::string(name) == "seed" ? 0 : 1)) {
            std::fprintf(stderr, "ricochet run: --%s %lld: must be %s\n", name, vm[name].as<long long>(),
                         std::string(name) == "seed" ? "non-negative" : "positive");
            return kUsage;
        }
    if (vm.count("seed")) system->reseed(std::uint64_t(vm["seed"].as<long long>()));
    if (vm.count("add-output"))
        for (const auto& spec : vm["add-output"].as<std::vector<std::string>>()) addPluginSpec(*system, "Output", spec);

    StopCondition stop;
    if (vm.count("collisions")) stop.collisions = std::uint64_t(vm["collisions"].as<long long>());
    if (vm.count("time")) {
        stop.time = vm["time"].as<double>();
        if (!(stop.time > system->simTime())) {
            std::fprintf(stderr, "ricochet run: --time %g is not after the state's time %s\n", stop.time,
                         formatDouble(system->simTime()).c_str());
            return kUsage;
        }
    }
    const std::string output = vm.count("output") ? vm["output"].as<std::string>() : "";
    const std::string resultsPath =
        vm.count("results") ? vm["results"].as<std::string>() : stem(output.empty() ? input : output) + ".results.xml";
    // Every output must be writable before the run starts, not found unwritable at its end.
    for (const std::string& path : {output, resultsPath, vm.count("summary") ? vm["summary"].as<std::string>() : ""})
        if (!path.empty()) checkWritable(path);

    Scheduler scheduler = startScheduler(*system, input);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const bool quiet = vm.count("quiet") > 0;
    const bool terminal = ::isatty(fileno(stderr));
    const auto progress = quiet ? std::function<void(const Progress&)>{}
                                : [terminal](const Progress& p) { printProgress(p, terminal); };

    // Snapshots: the run proceeds in chunks that end at each snapshot; stopping and going on inside one
    // scheduler changes nothing, so every snapshot is exactly the state an uninterrupted run passes through.
    Snapshots snapshots(stem(output.empty() ? input : output), vm.count("keep") ? vm["keep"].as<int>() : 0);
    const std::uint64_t everyCollisions = vm.count("snapshot-every-collisions") ? std::uint64_t(vm["snapshot-every-collisions"].as<long long>()) : 0;
    const double everyTime = vm.count("snapshot-every-time") ? vm["snapshot-every-time"].as<double>() : 0;
    if (vm.count("snapshot-every-time") && !(everyTime > 0)) {
        std::fprintf(stderr, "ricochet run: --snapshot-every-time must be positive\n");
        return kUsage;
    }
    std::string failure;
    try {
        if (vm.count("equilibrate")) {
            const auto equilibration = std::uint64_t(vm["equilibrate"].as<long long>());
            equilibrate(scheduler, *system, equilibration, stop.time, progress);
            if (stop.collisions != UINT64_MAX) stop.collisions += equilibration;
        }
        double nextSnapshotTime = everyTime > 0 ? system->simTime() + everyTime : INFINITY;
        while (true) {
            StopCondition chunk = stop;
            const std::uint64_t done = scheduler.runCollisions();
            chunk.collisions = stop.collisions == UINT64_MAX ? UINT64_MAX : stop.collisions - done;
            if (everyCollisions > 0) chunk.collisions = std::min(chunk.collisions, everyCollisions - done % everyCollisions);
            chunk.time = std::min(stop.time, nextSnapshotTime);
            scheduler.run(chunk, progress);
            const bool finished = scheduler.runCollisions() >= stop.collisions || system->simTime() >= stop.time;
            if (Scheduler::stopRequested() || finished) break;
            if (system->simTime() >= nextSnapshotTime) nextSnapshotTime += everyTime;
            scheduler.exportEvents();
            Results partial;
            scheduler.report(partial);
            snapshots.write(*system, partial, scheduler.runCollisions());
        }
    } catch (const RunError& e) {
        failure = e.what();
    } catch (const InputError& e) {  // a snapshot could not be written: stop, and save the state as for a failure
        failure = e.what();
    }
    if (!quiet && terminal) std::fputc('\n', stderr);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);

    // A plugin that found the run cannot meaningfully go on (inelastic collapse) stopped it after a complete
    // event: the state is consistent and is saved for inspection like an interrupted one.
    const std::string diagnosis = Scheduler::stopReason();
    std::string statePath = output;
    if (statePath.empty() && (gSignals || !failure.empty() || !diagnosis.empty()))
        statePath = stem(input) + ".interrupted.xml.gz";
    scheduler.exportEvents();
    try {
        if (!statePath.empty()) saveState(*system, statePath);
    } catch (const RunError& e) {  // a state the loader would refuse: kept beside, the good file untouched
        if (failure.empty()) failure = diagnosis;
        failure += (failure.empty() ? "" : "; ") + std::string(e.what());
        statePath.clear();
    }
    Results results;
    scheduler.report(results);
    if (!failure.empty()) results.text("run", "failure", failure);
    if (!diagnosis.empty()) results.text("run", "stopped", diagnosis);
    if (gSignals) results.text("run", "interrupted", "stopped by signal after " + std::to_string(scheduler.runCollisions()) + " collisions");
    // Results and summary together: if either cannot be written, neither replaces its old file.
    std::vector<std::pair<std::string, std::string>> reports{{resultsPath, results.toXml()}};
    if (vm.count("summary")) reports.emplace_back(vm["summary"].as<std::string>(), results.toJson());
    writeAtomically(reports);
    if (!quiet) printResults(results, input, scheduler, resultsPath);
    if (!failure.empty()) {
        std::fprintf(stderr, "ricochet run: run failed: %s%s\n", failure.c_str(),
                     statePath.empty() ? "" : ("; the state at failure is in " + statePath).c_str());
        return kRunFailed;
    }
    if (!diagnosis.empty() && !gSignals) {
        std::fprintf(stderr, "ricochet run: stopped after %llu collisions: %s; state in %s, results in %s\n",
                     (unsigned long long)scheduler.runCollisions(), diagnosis.c_str(), statePath.c_str(), resultsPath.c_str());
        return kStoppedByPlugin;
    }
    if (gSignals) {
        std::fprintf(stderr, "ricochet run: interrupted; state in %s, results in %s\n", statePath.c_str(), resultsPath.c_str());
        return gSignalNumber == SIGTERM ? kTerminated : kInterrupted;
    }
    return kOk;
}

}  // namespace ricochet::cli
