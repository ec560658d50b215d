#pragma once
// Child processes of a sweep: each task step is the ricochet program itself run in a process of its own,
// so a task that crashes takes nothing else with it.
#include <string>
#include <vector>

namespace ricochet::sweep {

struct ChildExit {
    bool started = false;
    int exitCode = -1;  ///< valid when the child exited normally
    int signal = 0;     ///< the signal that killed it, or 0
    bool ok() const { return started && signal == 0 && exitCode == 0; }
    std::string describe() const;
};

/// Runs argv[0] with argv, stdout and stderr appended to `logPath`, and waits. The child dies with the
/// thread that started it (PR_SET_PDEATHSIG), so killing a sweep leaves no orphan runs behind.
ChildExit runChild(const std::vector<std::string>& argv, const std::string& logPath);

/// The running program (/proc/self/exe), for spawning `ricochet init` and `ricochet run`.
std::string selfExecutable();

/// A sweep asked to stop (SIGINT/SIGTERM): no new children start, running ones get SIGTERM.
void requestStop(int signal);
bool stopRequested();
int stopSignal();
/// Installs SIGINT/SIGTERM handlers that call requestStop; children get the signal from stopChildren().
void installStopHandlers();
/// Sends SIGTERM to every running child (called by the coordinator when a stop was requested).
void stopChildren();

/// Last non-empty line of a text file (a failed step's error message), or "".
std::string lastLine(const std::string& path);

}  // namespace ricochet::sweep
