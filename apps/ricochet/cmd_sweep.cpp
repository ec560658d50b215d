// ricochet sweep: a grid of state points × independent runs, each task a normal `ricochet init` + `ricochet
// run` in a folder of its own, on local worker processes (--jobs) or on MPI ranks (mpirun, srun).
#include "commands.hpp"
#include "options.hpp"
#include "sweep/coordinator.hpp"
#include "sweep/mpi_workers.hpp"
#include "sweep/process.hpp"
#include "sweep/report.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/state_file.hpp"

#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

namespace ricochet::cli {

namespace fs = std::filesystem;
using namespace ricochet::sweep;

namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// The sweep a folder was made for: its own copy of the sweep file (and of the reference file), so
/// --status and --table need nothing else and a restart cannot silently mix two different sweeps.
SweepSpec folderSweep(const std::string& dir) {
    const std::string copy = dir + "/sweep.xml";
    if (!fs::exists(copy)) throw InputError(dir + ": not a sweep folder (no sweep.xml)");
    SweepSpec spec = loadSweep(copy, false);
    if (fs::exists(dir + "/reference.csv")) spec.referencePath = dir + "/reference.csv";
    return spec;
}

/// Only one coordinator per folder; the lock lives as long as the process.
bool lockFolder(const std::string& dir) {
    static int fd = -1;
    fd = ::open((dir + "/sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    return fd >= 0 && (::flock(fd, LOCK_EX | LOCK_NB) == 0 || errno != EWOULDBLOCK);
}

/// Creates or checks the output folder. Returns an exit status, 0 to go on.
int prepareFolder(const std::string& sweepFile, const SweepSpec& spec, const std::string& dir) {
    fs::create_directories(dir + "/tasks");
    if (!lockFolder(dir)) {
        std::fprintf(stderr, "ricochet sweep: another sweep is running on %s\n", dir.c_str());
        return kRunFailed;
    }
    const std::string copy = dir + "/sweep.xml", text = readFile(sweepFile);
    // Same tasks, same pieces: the folder can go on (table keys, reference and comments may have changed).
    if (fs::exists(copy) && loadSweep(copy, false).fingerprint() != spec.fingerprint()) {
        std::fprintf(stderr, "ricochet sweep: %s holds a different sweep (the grid, runs or lengths of %s differ from "
                             "%s); use another --out\n", dir.c_str(), copy.c_str(), sweepFile.c_str());
        return kUsage;
    }
    writeAtomically(copy, text);
    if (!spec.referencePath.empty()) writeAtomically(dir + "/reference.csv", readFile(spec.referencePath));
    return kOk;
}

int runSweep(const std::string& sweepFile, const std::string& dir, int jobs, bool retryFailed, bool quiet) {
    const SweepSpec spec = loadSweep(sweepFile);
    const auto tasks = spec.tasks();
    TaskContext context{&spec, fs::absolute(dir).lexically_normal().string(), selfExecutable(), retryFailed};
    SweepOptions options{quiet};
    if (launchedAsMpiRanks())
        return runOnMpiRanks(context, tasks, jobs, options, [&] { return prepareFolder(sweepFile, spec, dir); });
    if (jobs < 1) {
        std::fprintf(stderr, "ricochet sweep: --jobs must be at least 1 without MPI\n");
        return kUsage;
    }
    if (int status = prepareFolder(sweepFile, spec, dir)) return status;
    installStopHandlers();
    std::vector<std::unique_ptr<WorkerSlot>> slots;
    for (int j = 0; j < jobs; ++j) slots.push_back(localSlot(context, tasks));
    return coordinate(context, tasks, slots, options);
}

}  // namespace

int sweep(const std::vector<std::string>& args) {
    po::options_description options("options");
    options.add_options()
        ("help,h", "show this help")
        ("sweep", po::value<std::string>(), "sweep file (XML; positional)")
        ("out,o", po::value<std::string>(), "output folder: one sub-folder per task, restartable")
        ("jobs,j", po::value<int>()->default_value(1),
         "local worker processes (under MPI: workers on rank 0 besides the other ranks; 0 = rank 0 only coordinates)")
        ("status", po::value<std::string>(), "show what is done, running, stopped and failed in this folder")
        ("table", po::value<std::string>(), "print the table (CSV, one row per state point) of this folder")
        ("retry-failed", "run failed tasks again (by default a failed task stays failed)")
        ("recombine", po::value<std::string>(), "rewrite every finished task's result.json in this folder from its pieces")
        ("quiet,q", "no progress line");
    po::positional_options_description positional;
    positional.add("sweep", 1);
    po::variables_map vm;
    const std::string synopsis = std::string("FILE.xml --out DIR [--jobs N] | --status DIR | --table DIR\n") +
                                 "  (this build: MPI " + (builtWithMpi() ? "on: mpirun/srun start ranks" : "off: local workers only") + ")";
    if (auto status = parseOptions("sweep", synopsis, options, positional, args, vm))
        return *status;
    if (vm.count("status")) {
        const std::string dir = vm["status"].as<std::string>();
        return printStatus(folderSweep(dir), dir, std::cout);
    }
    if (vm.count("recombine")) {
        const std::string dir = vm["recombine"].as<std::string>();
        const SweepSpec spec = folderSweep(dir);
        TaskContext context{&spec, dir, selfExecutable(), false};
        int count = 0;
        for (const auto& t : spec.tasks()) count += recombineTask(context, t);
        std::printf("recombined %d finished tasks\n", count);
        return kOk;
    }
    if (vm.count("table")) {
        const std::string dir = vm["table"].as<std::string>();
        std::ostringstream table;  // all or nothing: a bad result file must not leave half a table
        printTable(folderSweep(dir), dir, table);
        std::cout << table.str();
        return kOk;
    }
    if (!vm.count("sweep") || !vm.count("out")) {
        std::fprintf(stderr, "ricochet sweep: give a sweep file and --out DIR, or --status DIR, or --table DIR "
                             "(try 'ricochet sweep --help')\n");
        return kUsage;
    }
    return runSweep(vm["sweep"].as<std::string>(), vm["out"].as<std::string>(), vm["jobs"].as<int>(),
                    vm.count("retry-failed") > 0, vm.count("quiet") > 0);
}

}  // namespace ricochet::cli
