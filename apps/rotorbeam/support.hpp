#pragma once
// What the subcommands share: the stop flag that SIGINT/SIGTERM set, and the Python modules
// that draw the figures and write the reports (rotorbeam.plot, rotorbeam.report).

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace rotorbeam::cli {

/// Installs handlers for SIGINT and SIGTERM that set the returned flag; the handler restores
/// the default action, so a second signal ends the process at once (for a command stuck in
/// a long computation).
const std::atomic<bool>& stop_on_signals();

/// The folder that holds the Python package rotorbeam/ whose figure and report modules the
/// tool runs: $ROTORBEAM_PYTHON_DIR; the package around the tool (pip's rotorbeam/_bin/);
/// the installed <prefix>/share/rotorbeam/python; the build tree's python/; or the source
/// tree's python/. RunError if none holds it.
std::filesystem::path find_python_package_dir();

/// Runs `python3 -m <module> <arguments...>` (no shell) with find_python_package_dir() first
/// on PYTHONPATH and matplotlib's Agg backend. The interpreter: $ROTORBEAM_PYTHON, else
/// Debian's /usr/bin/python3 when present, else python3 on PATH. RunError naming `what` and
/// saying that `results` are complete when it cannot start or does not exit with 0.
void run_python_module(const std::string& module, const std::vector<std::string>& arguments,
                       const std::string& what, const std::filesystem::path& results);

}  // namespace rotorbeam::cli
