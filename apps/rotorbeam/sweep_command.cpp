// rotorbeam sweep SPEC.toml [--out DIR] [--jobs J] [--only ID]... [--quiet] [--report]
// rotorbeam sweep SPEC.toml [--out DIR] --list | --case ID   (for python/rotorbeam/sweep.py)
// rotorbeam sweep-report DIR
// Sweeps and Monte-Carlo studies (study/sweep.hpp), resumable; figures and report.md by
// `python3 -m rotorbeam.report sweep` (python/rotorbeam/report/sweep.py).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include "commands.hpp"
#include "rotorbeam/config/sweep_spec.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/study/sweep.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct SweepArguments {
  std::string spec;
  std::string out;
  int jobs = 0;
  std::vector<std::string> only;
  bool quiet = false;
  bool report = false;
  bool list = false;     // print the cases as JSON and run nothing
  std::string one_case;  // --case: run this one case (for a distributed driver)
};

std::string duration(double seconds) {
  if (seconds < 0.0 || !std::isfinite(seconds)) return "?";
  char text[32];
  const long whole = std::lround(seconds);
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%.1fs", seconds);
  } else if (whole < 3600) {
    std::snprintf(text, sizeof text, "%ldm%02lds", whole / 60, whole % 60);
  } else {
    std::snprintf(text, sizeof text, "%ldh%02ldm", whole / 3600, whole / 60 % 60);
  }
  return text;
}

// One line rewritten in place on a terminal; elsewhere (a log) a plain line at most every 10 s.
class SweepDisplay {
 public:
  explicit SweepDisplay(std::string header)
      : terminal_(::isatty(STDERR_FILENO) != 0), header_(std::move(header)) {}

  void operator()(const SweepProgress& p) {
    if (!header_.empty()) {  // once the spec and the directory have been accepted
      std::fprintf(stderr, "rotorbeam sweep: %zu cases (%zu already complete) %s\n", p.total,
                   p.skipped, header_.c_str());
      header_.clear();
    }
    if (!terminal_ && !p.finished && p.elapsed - last_ < 10.0) return;
    last_ = p.elapsed;
    char line[200];
    std::snprintf(line, sizeof line,
                  "[%zu/%zu] done, %zu failed, %zu running | elapsed %s, %s left", p.complete,
                  p.total, p.failed, p.running, duration(p.elapsed).c_str(),
                  p.remaining < 0.0 ? "?" : duration(p.remaining).c_str());
    if (terminal_) {
      std::fprintf(stderr, "\r\033[K%s%s", line, p.finished ? "\n" : "");
    } else {
      std::fprintf(stderr, "%s\n", line);
    }
    std::fflush(stderr);
  }

 private:
  bool terminal_;
  std::string header_;
  double last_ = -1e9;
};

// --list: what a driver needs to run the cases elsewhere (python/rotorbeam/sweep.py).
void list_cases(const SweepSpec& spec, const std::filesystem::path& directory) {
  std::cout << sweep_listing(spec, expand_sweep(spec), directory).dump(1) << '\n';
}

// --case ID: one case into DIR/cases/ID, its record on stdout. Exit status 0 when the case
// has a record (whatever its status: a failed case is a result), 1 if a signal stopped it.
void run_one_case(const SweepSpec& spec, const std::filesystem::path& directory,
                  const std::string& id) {
  const nlohmann::json record = run_one_sweep_case(spec, directory, id, &stop_on_signals());
  std::cout << record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  if (record["status"] == "interrupted") throw RunError("interrupted: case " + id + " not run");
}

void run_sweep_command(const SweepArguments& arguments) {
  const SweepSpec spec = load_sweep_spec(arguments.spec);
  const std::filesystem::path directory = arguments.out.empty()
                                              ? std::filesystem::path("results") / spec.name
                                              : std::filesystem::path(arguments.out);
  if (arguments.list) return list_cases(spec, directory);
  if (!arguments.one_case.empty()) return run_one_case(spec, directory, arguments.one_case);
  // SIGTERM/SIGINT: running cases stop at their next step and are not recorded (they run
  // again next time); a second signal ends the process at once.
  const std::atomic<bool>& stop_requested = stop_on_signals();
  SweepRunOptions options;
  options.jobs = arguments.jobs;
  options.only = arguments.only;
  options.interrupt = &stop_requested;
  SweepDisplay display("into " + directory.string() + ", " +
                       std::to_string(arguments.jobs > 0
                                          ? arguments.jobs
                                          : std::max(1u, std::thread::hardware_concurrency())) +
                       " jobs");
  if (!arguments.quiet) options.progress = std::ref(display);
  const SweepOutcome outcome = run_sweep(spec, directory, options);
  std::cout << "rotorbeam sweep: " << outcome.complete << " of " << outcome.distinct
            << " cases complete (ran " << outcome.ran << ", " << outcome.skipped
            << " already done; " << outcome.failed << " failed, of which " << outcome.invalid
            << " invalid) in " << duration(outcome.wall_time) << "; results in "
            << (directory / "results.csv").string() << '\n';
  if (outcome.interrupted) {
    throw RunError("interrupted: " + std::to_string(outcome.complete) + " of " +
                   std::to_string(outcome.distinct) +
                   " cases complete; run the same command again to run the other " +
                   std::to_string(outcome.distinct - outcome.complete));
  }
  if (outcome.complete < outcome.distinct && arguments.only.empty()) {
    throw RunError(std::to_string(outcome.distinct - outcome.complete) + " cases are not complete");
  }
  if (arguments.report) {
    run_python_module("rotorbeam.report", {"sweep", directory.string()}, "sweep report", directory);
    std::cout << "rotorbeam sweep: report in " << (directory / "report.md").string() << '\n';
  }
}

void run_report_command(const std::string& directory) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(std::filesystem::path(directory) / "sweep.json", error)) {
    throw InputError("\"" + directory +
                     "\" holds no sweep (no sweep.json); give the --out directory of a sweep");
  }
  run_python_module("rotorbeam.report", {"sweep", directory}, "sweep report", directory);
  std::cout << "rotorbeam sweep-report: report in "
            << (std::filesystem::path(directory) / "report.md").string() << '\n';
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto arguments = std::make_shared<SweepArguments>();
  CLI::App* command = app.add_subcommand("sweep",
                                         "Run every case of a sweep spec (grid, zip, random axes "
                                         "over configuration keys) in parallel; resumable: "
                                         "complete cases are skipped");
  command->add_option("spec", arguments->spec, "Sweep specification (TOML; examples/sweeps/)")
      ->required();
  command->add_option("--out", arguments->out, "Output directory (default: results/<spec name>/)");
  command->add_option("--jobs", arguments->jobs,
                      "Cases run in parallel (default: the machine's cores)");
  command->add_option(
      "--only", arguments->only,
      "Run only this case (id or unique prefix, repeatable), again, keeping all its files");
  command->add_flag("--quiet", arguments->quiet, "No progress line");
  CLI::Option* list =
      command->add_flag("--list", arguments->list,
                        "Print every case (id, values, complete in --out or not) as JSON; "
                        "run nothing");
  CLI::Option* one = command->add_option(
      "--case", arguments->one_case,
      "Run this one case (exact id) into --out with the spec's outputs and print its record "
      "(JSON), without locking the directory or rebuilding the tables: for a distributed "
      "driver (python3 -m rotorbeam.sweep); a complete case is not run again");
  list->excludes(one);
  CLI::Option* report_flag = command->add_flag(
      "--report", arguments->report, "Then write the figures and report.md (as sweep-report)");
  for (CLI::Option* option : {list, one}) {
    option->excludes(report_flag);
    option->excludes("--only");
  }
  command->callback([arguments] { run_sweep_command(*arguments); });

  auto directory = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("sweep-report",
                                        "Figures and report.md of a sweep: maps over grid axes, "
                                        "histograms, requirements, worst cases");
  report->add_option("dir", *directory, "The sweep's output directory")->required();
  report->callback([directory] { run_report_command(*directory); });
}

}  // namespace rotorbeam::cli
