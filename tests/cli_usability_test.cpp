// A run as a user meets it, end to end: --version, init, the progress line on a terminal and
// not in a pipe, and the figures of finished, diverged and interrupted runs (rotorbeam plot,
// which runs `python3 -m rotorbeam.plot` without a shell, and says why when it cannot).

#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_support.hpp"

namespace rotorbeam::testing {
namespace {

class CliUsability : public CliFixture {
 protected:
  // The tool on a pseudo-terminal (stdin, stdout and stderr): everything it printed there.
  CliResult run_on_terminal(const std::vector<std::string>& arguments) const {
    std::vector<std::string> all = {ROTORBEAM_CLI};
    all.insert(all.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& argument : all) argv.push_back(argument.data());
    argv.push_back(nullptr);
    int terminal = -1;
    const pid_t pid = ::forkpty(&terminal, nullptr, nullptr, nullptr);
    if (pid == 0) {
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    CliResult result;
    EXPECT_GT(pid, 0) << "forkpty failed";
    if (pid <= 0) return result;
    char buffer[4096];
    for (;;) {
      const ssize_t count = ::read(terminal, buffer, sizeof buffer);
      if (count <= 0) break;  // EIO once the child has closed its side
      result.output.append(buffer, static_cast<std::size_t>(count));
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(terminal);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
  }

  // An SDRE run of about a second of wall time, AM n = 1 (the line is rewritten every 0.25 s).
  std::vector<std::string> long_run(const std::string& out_name) const {
    return {"run",   kExamples + "assumed_modes.toml", "--set", "time.end=10",
            "--out", (dir_ / out_name).string()};
  }
  /// A run that takes seconds of wall time even on an idle machine (the FD N = 21 SDRE loop,
  /// about 1.5 s of wall time per simulated second), longer than the terminal's 0.25 s
  /// between lines: the 10 s AM run above can end in 0.2 s and show no line.
  std::vector<std::string> slow_run(const std::string& out_name) const {
    return {"run",   kExamples + "finite_difference.toml",
            "--set", "time.end=1",
            "--out", (dir_ / out_name).string()};
  }
};

TEST_F(CliUsability, VersionIsTheProjectVersion) {
  const CliResult result = run({"--version"});
  EXPECT_EQ(result.status, 0) << result.error;
  EXPECT_EQ(
      result.output.rfind(std::string("rotorbeam ") + ROTORBEAM_PROJECT_VERSION + " (commit ", 0),
      0u)
      << result.output;
  for (const char* part : {"compiler: ", "LAPACK ", "SLICOT "})
    EXPECT_NE(result.output.find(part), std::string::npos) << part << " in " << result.output;

  // summary.json of a run records the same build.
  ASSERT_EQ(run_example({"time.end=0.01"}).status, 0);
  const nlohmann::json summary = nlohmann::json::parse(read_text(out() / "summary.json"));
  EXPECT_EQ(summary["build"]["version"], ROTORBEAM_PROJECT_VERSION);
  const std::string commit = summary["build"]["commit"];
  EXPECT_NE(result.output.find("(commit " + commit + ")"), std::string::npos);
}

TEST_F(CliUsability, InitWritesAConfigurationThatRunsAndRefusesToOverwrite) {
  const fs::path file = dir_ / "start.toml";
  CliResult result = run({"init", file.string(), "--preset", "paper"});
  ASSERT_EQ(result.status, 0) << result.error;
  const std::string text = read_text(file);
  EXPECT_NE(text.find("mode = \"sdre\""), std::string::npos);
  // A second init does not replace the user's edits, unless asked.
  write_file("start.toml", text + "# my edit\n");
  expect_input_error(run({"init", file.string()}), {"start.toml", "exists", "--overwrite"});
  EXPECT_NE(read_text(file).find("# my edit"), std::string::npos);
  ASSERT_EQ(run({"init", file.string(), "--overwrite"}).status, 0);
  EXPECT_EQ(read_text(file).find("# my edit"), std::string::npos);
  expect_input_error(run({"init", (dir_ / "x.toml").string(), "--preset", "heli"}),
                     {"--preset \"heli\"", "\"paper\""});
  // The file is a configuration the tool runs (the paper preset, 10 ms of it).
  EXPECT_EQ(run_config(file.string(), {"time.end=0.01"}).status, 0);
}

TEST_F(CliUsability, ProgressLineOnATerminalNotInAPipe) {
  const CliResult terminal = run_on_terminal(slow_run("tty"));
  ASSERT_EQ(terminal.status, 0) << terminal.output;
  // The line is rewritten in place: carriage return, then the line, cleared to its end.
  const std::size_t at = terminal.output.find("\rrun: t = ");
  ASSERT_NE(at, std::string::npos) << terminal.output;
  const std::string line =
      terminal.output.substr(at + 1, terminal.output.find('\033', at) - at - 1);
  for (const char* part : {" of 1 s (", " %), ", " elapsed", " left", " Riccati updates/s"})
    EXPECT_NE(line.find(part), std::string::npos) << part << " in: " << line;
  EXPECT_NE(terminal.output.find("rotorbeam: ok: simulated 1 s"), std::string::npos);

  // In a pipe (files here): no carriage returns or escapes, and a run of a few seconds is
  // shorter than the interval between plain lines.
  const CliResult piped = run(long_run("pipe"));
  ASSERT_EQ(piped.status, 0) << piped.error;
  EXPECT_EQ(piped.error.find('\r'), std::string::npos) << piped.error;
  EXPECT_EQ(piped.error.find('\033'), std::string::npos) << piped.error;

  // --quiet: nothing but the result line, even on a terminal.
  std::vector<std::string> quiet = long_run("quiet");
  quiet.push_back("--quiet");
  const CliResult silent = run_on_terminal(quiet);
  ASSERT_EQ(silent.status, 0) << silent.output;
  EXPECT_EQ(silent.output.find("run: t = "), std::string::npos) << silent.output;
}

// A complete PNG: signature, IHDR of a figure's size, IEND at the end.
void expect_png(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const std::string bytes = read_text(path);
  ASSERT_GT(bytes.size(), 20000u) << "too small for a figure";
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  const auto big_endian = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t k = 0; k < 4; ++k)
      value = value << 8 | static_cast<unsigned char>(bytes[at + k]);
    return value;
  };
  EXPECT_GE(big_endian(16), 800u) << "width";
  EXPECT_GE(big_endian(20), 600u) << "height";
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
}

void expect_figures(const CliResult& result, const fs::path& figures) {
  EXPECT_EQ(result.status, 0) << result.error;
  expect_png(figures / "overview.png");
  expect_png(figures / "beam.png");
}

TEST_F(CliUsability, PlotsAFinishedRun) {
  // run --plot draws into <out>/figures.
  ASSERT_EQ(run_config(kExamples + "assumed_modes.toml", {"time.end=0.2"}, {"--plot"}).status, 0);
  expect_png(out() / "figures" / "overview.png");
  expect_png(out() / "figures" / "beam.png");
  expect_figures(run({"plot", out().string(), "--out", (dir_ / "elsewhere").string()}),
                 dir_ / "elsewhere");
}

TEST_F(CliUsability, PlotsADivergedRunToWhereItStopped) {
  // As CliErrors.NonFiniteStateStopsTheRun: the spin-up drives the beam past the step's bound.
  ASSERT_EQ(run_example({"control.torque=1e6", "limits.tip_deflection=1e300"}).status, 1);
  expect_figures(run({"plot", out().string()}), out() / "figures");
}

TEST_F(CliUsability, PlotsAnInterruptedRun) {
  const pid_t pid = spawn({"run", kExamples + "finite_difference.toml", "--set", "time.end=100",
                           "--out", out().string()});
  ASSERT_GT(pid, 0);
  const auto start = std::chrono::steady_clock::now();
  std::size_t lines = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::string text = read_text(out() / "timeseries.csv");
    lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    if (lines > 20) break;
  }
  ASSERT_GT(lines, 20u);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  ASSERT_EQ(wait_for(pid).status, 1);
  ASSERT_NE(read_text(out() / "summary.json").find("\"interrupted\""), std::string::npos);
  expect_figures(run({"plot", out().string()}), out() / "figures");
}

TEST_F(CliUsability, PlotRefusesADirectoryWithoutResults) {
  fs::create_directories(dir_ / "empty");
  expect_input_error(run({"plot", (dir_ / "empty").string()}), {"no run results"});
  expect_input_error(run({"plot", (dir_ / "missing").string()}), {"not a directory"});
  EXPECT_FALSE(fs::exists(dir_ / "empty" / "figures"));
}

TEST_F(CliUsability, PlotsIntoAFolderWhoseNameAShellWouldReadAsCode) {
  // The figures' process gets the folder as one argument (no shell, no quoting).
  const fs::path odd = dir_ / "it's a \"run\" $(touch pwned) `x` ; y";
  const CliResult result = run({"run", kExamples + "open_loop.toml", "--set", "time.end=0.05",
                                "--out", odd.string(), "--plot"});
  expect_figures(result, odd / "figures");
  EXPECT_FALSE(fs::exists("pwned")) << "the folder name was run as a command";
}

// Sets an environment variable of the tool for one scope (the tests of a binary run one by one).
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnvironment() { ::unsetenv(name_); }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
};

void expect_run_failure(const CliResult& result, const std::vector<std::string>& fragments) {
  EXPECT_EQ(result.status, 1) << result.error;
  EXPECT_EQ(result.error.rfind("rotorbeam: run failed: the run figures ", 0), 0u) << result.error;
  EXPECT_EQ(std::count(result.error.begin(), result.error.end(), '\n'), 1) << result.error;
  for (const std::string& fragment : fragments) {
    EXPECT_NE(result.error.find(fragment), std::string::npos)
        << "no \"" << fragment << "\" in: " << result.error;
  }
}

TEST_F(CliUsability, FiguresThatCannotBeDrawnSayWhyAndKeepTheResults) {
  ASSERT_EQ(run_example({"time.end=0.02"}).status, 0);
  const std::string complete = "the results in " + out().string() + " are complete";
  {
    const ScopedEnvironment python("ROTORBEAM_PYTHON", "/nonexistent/python3");
    expect_run_failure(run({"plot", out().string()}),
                       {"could not start", "/nonexistent/python3 -m rotorbeam.plot run",
                        "No such file", complete});
  }
  {
    const ScopedEnvironment python("ROTORBEAM_PYTHON", "false");  // starts, exits with 1
    expect_run_failure(run({"plot", out().string()}),
                       {"failed (false -m rotorbeam.plot run ", "exit status 1", complete});
  }
  {
    fs::create_directories(dir_ / "empty");
    const ScopedEnvironment folder("ROTORBEAM_PYTHON_DIR", (dir_ / "empty").string());
    const CliResult result = run({"plot", out().string()});
    EXPECT_EQ(result.status, 1) << result.error;
    EXPECT_NE(result.error.find("ROTORBEAM_PYTHON_DIR=" + (dir_ / "empty").string() +
                                " holds no rotorbeam/__init__.py"),
              std::string::npos)
        << result.error;
  }
  EXPECT_FALSE(fs::exists(out() / "figures" / "overview.png"));
}

}  // namespace
}  // namespace rotorbeam::testing
