#include "support.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "rotorbeam/errors.hpp"

#ifndef ROTORBEAM_SOURCE_DIR
#define ROTORBEAM_SOURCE_DIR "."
#endif

extern char** environ;

namespace rotorbeam::cli {

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void request_stop(int signal_number) {
  stop_requested.store(true);
  std::signal(signal_number, SIG_DFL);
}

bool holds_package(const std::filesystem::path& folder) {
  std::error_code error;
  return std::filesystem::is_regular_file(folder / "rotorbeam" / "__init__.py", error);
}

std::string python_interpreter() {
  if (const char* python = std::getenv("ROTORBEAM_PYTHON"); python != nullptr && *python != '\0')
    return python;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// The environment of this process with `package_dir` first on PYTHONPATH and, unless set,
/// MPLBACKEND=Agg (figures go to files; no window whatever $DISPLAY says).
std::vector<std::string> child_environment(const std::filesystem::path& package_dir) {
  const std::string path_prefix = "PYTHONPATH=";
  std::vector<std::string> environment;
  std::string python_path = path_prefix + package_dir.string();
  bool backend_set = false;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string variable = *entry;
    if (variable.rfind(path_prefix, 0) == 0) {  // the user's path stays, after the package's
      if (variable.size() > path_prefix.size())
        python_path += ":" + variable.substr(path_prefix.size());
      continue;
    }
    backend_set = backend_set || variable.rfind("MPLBACKEND=", 0) == 0;
    environment.push_back(variable);
  }
  environment.push_back(python_path);
  if (!backend_set) environment.emplace_back("MPLBACKEND=Agg");
  return environment;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  for (std::string& text : strings) pointers.push_back(text.data());
  pointers.push_back(nullptr);
  return pointers;
}

std::string command_text(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& argument : argv) text += (text.empty() ? "" : " ") + argument;
  return text;
}

}  // namespace

const std::atomic<bool>& stop_on_signals() {
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  return stop_requested;
}

std::filesystem::path find_python_package_dir() {
  if (const char* dir = std::getenv("ROTORBEAM_PYTHON_DIR"); dir != nullptr && *dir != '\0') {
    if (holds_package(dir)) return dir;
    throw RunError(std::string("ROTORBEAM_PYTHON_DIR=") + dir + " holds no rotorbeam/__init__.py");
  }
  std::error_code error;
  const std::filesystem::path bin =
      std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
  // pip's wheel: <site-packages>/rotorbeam/_bin/rotorbeam, the package around the tool.
  if (bin.filename() == "_bin" && holds_package(bin.parent_path().parent_path()))
    return bin.parent_path().parent_path();
  for (const std::filesystem::path& candidate :
       {bin.parent_path() / "share/rotorbeam/python",  // cmake --install: <prefix>/bin/rotorbeam
        bin / "python",                                // the build tree: build/rotorbeam
        std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "python"}) {
    if (holds_package(candidate)) return candidate;
  }
  throw RunError("the Python package rotorbeam (its figure and report modules) was not found for " +
                 (bin / "rotorbeam").string() +
                 " (set ROTORBEAM_PYTHON_DIR to the folder that holds rotorbeam/)");
}

void run_python_module(const std::string& module, const std::vector<std::string>& arguments,
                       const std::string& what, const std::filesystem::path& results) {
  std::vector<std::string> argv = {python_interpreter(), "-m", module};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::vector<std::string> environment = child_environment(find_python_package_dir());
  std::vector<char*> argv_pointers = c_strings(argv);
  std::vector<char*> environment_pointers = c_strings(environment);
  const std::string command = command_text(argv);
  const std::string complete = "; the results in " + results.string() + " are complete";

  pid_t child = 0;
  const int spawn_error = posix_spawnp(&child, argv[0].c_str(), nullptr, nullptr,
                                       argv_pointers.data(), environment_pointers.data());
  if (spawn_error != 0) {
    throw RunError("the " + what + " could not start (" + command + ": " +
                   std::strerror(spawn_error) + ")" + complete);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR)
      throw RunError("the " + what + " (" + command + "): " + std::strerror(errno) + complete);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  throw RunError("the " + what + " failed (" + command + ", " + how + ")" + complete);
}

}  // namespace rotorbeam::cli
