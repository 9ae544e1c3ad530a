// rotorbeam paper [--out DIR] [--overwrite] [--set ...] [--end T] [--nodes N] [--jobs J]
// [--model paper|stiffened|physical]: the paper's study (paper §5) in parallel, then figures and
// report.md by the Python module rotorbeam.report.paper.

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <set>
#include <string>

#include "commands.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/file_manifest.hpp"
#include "rotorbeam/study/paper_study.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct PaperArguments {
  std::string out = "results/paper";
  PaperStudyOptions study;
  bool report = true;
  bool no_variants = false;
  std::string model;        ///< --model, "" when not given
  bool stiffening = false;  ///< --stiffening, the same as --model stiffened
};

PaperStudyModel parse_model(const PaperArguments& arguments) {
  if (arguments.model.empty())
    return arguments.stiffening ? PaperStudyModel::stiffened : PaperStudyModel::paper;
  std::string names;
  for (PaperStudyModel model : kPaperStudyModels) {
    if (arguments.model == to_string(model)) {
      if (arguments.stiffening && model != PaperStudyModel::stiffened) {
        throw InputError("--stiffening is --model stiffened; it contradicts --model " +
                         arguments.model);
      }
      return model;
    }
    names += (names.empty() ? "\"" : ", \"") + std::string(to_string(model)) + "\"";
  }
  throw InputError("--model \"" + arguments.model + "\": unknown; allowed: " + names);
}

class ProgressDisplay {
 public:
  ProgressDisplay()
      : terminal_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

  void operator()(const std::vector<CaseProgress>& cases) {
    const double now = seconds_since_start();
    std::size_t done = 0;
    for (const CaseProgress& c : cases) done += c.finished ? 1 : 0;
    // Plain output: one line per finished case, and the running ones every 15 s.
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const CaseProgress& c = cases[i];
      if (c.finished && reported_.size() <= i) reported_.resize(cases.size(), false);
      if (c.finished && !reported_[i]) {
        reported_[i] = true;
        clear_line();
        const std::string row =
            fmt::format("[{}/{}] {:<26} {:<16} simulated {:.3g} s in {:.1f} s\n", done,
                        cases.size(), c.id, to_string(c.status), c.simulated, c.elapsed);
        std::fputs(row.c_str(), stderr);  // fmt::print would throw if stderr is closed
      }
    }
    if (terminal_ ? now - last_ < 0.5 : now - last_ < 15.0) return;
    last_ = now;
    std::string line;
    for (const CaseProgress& c : cases) {
      if (c.finished || c.simulated <= 0.0) continue;
      const double remaining = c.elapsed * (c.end - c.simulated) / c.simulated;
      fmt::format_to(std::back_inserter(line),
                     "{} t={:.2f}/{:.2f} s, elapsed {:.2f} s, ~{:.2f} s left   ", c.id, c.simulated,
                     c.end, c.elapsed, remaining);
    }
    if (line.empty()) return;
    if (terminal_) {
      std::fputs(("\r\033[K" + line.substr(0, 200)).c_str(), stderr);
    } else {
      std::fputs(("running: " + line + "\n").c_str(), stderr);
    }
    std::fflush(stderr);
  }

  void clear_line() const {
    if (terminal_) std::fputs("\r\033[K", stderr);
  }

 private:
  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  double last_ = -1e9;
  std::vector<bool> reported_;
};

void run(PaperArguments& arguments) {
  arguments.study.variants = !arguments.no_variants;
  arguments.study.model = parse_model(arguments);
  const std::filesystem::path directory(arguments.out);
  check_paper_study(arguments.study, directory);  // bad input is reported before anything else
  ProgressDisplay display;
  // SIGTERM/SIGINT: running cases stop at their next step and keep their files, no other case
  // starts; study.json lists the interrupted and the never started cases, the report covers
  // what finished and says it is partial (exit status 1). A second signal ends it at once.
  arguments.study.interrupt = &stop_on_signals();
  std::cerr << "rotorbeam paper: running the study into " << directory.string() << '\n';
  const nlohmann::json study = run_paper_study(arguments.study, directory, std::ref(display));
  display.clear_line();
  std::cerr << "rotorbeam paper: " << study["cases"].size() << " cases in "
            << study["wall_time"]["total"].get<double>() << " s wall time (sum of case times "
            << study["wall_time"]["sequential_estimate"].get<double>() << " s)\n";
  const bool interrupted = study["state"] == "interrupted";
  if (study.contains("overwrite_note"))
    std::cerr << "rotorbeam paper: note: " << study["overwrite_note"].get<std::string>() << '\n';
  if (arguments.report) {
    // The report's files join the manifest (file_manifest.hpp), so --overwrite removes them.
    const std::set<std::string> before = list_output_files(directory);
    const auto record_report = [&] {
      FileManifest manifest = FileManifest::open(directory, "paper");
      manifest.add_new(before);
      manifest.write(true);
    };
    try {
      run_python_module("rotorbeam.report", {"paper", directory.string()}, "paper report",
                        directory);
    } catch (const RunError&) {
      record_report();
      throw;
    }
    record_report();
    std::cout << "rotorbeam paper: " << (interrupted ? "partial report" : "report") << " in "
              << (directory / "report.md").string() << '\n';
  }
  if (interrupted) {
    throw RunError("interrupted: " + std::to_string(study["interrupted_cases"].size()) +
                   " cases stopped, " + std::to_string(study["not_started_cases"].size()) +
                   " not started (see study.json); the finished cases keep their files");
  }
  bool all_ok = true;
  for (const auto& c : study["cases"])
    all_ok = all_ok && c["status"] == to_string(SimulationStatus::ok);
  if (!all_ok) throw RunError("some cases did not finish (see study.json and report.md)");
}

}  // namespace

void add_paper_command(CLI::App& app) {
  auto arguments = std::make_shared<PaperArguments>();
  CLI::App* command =
      app.add_subcommand("paper",
                         "Run the paper's twelve cases (and the weighting and 3-mode variants) in "
                         "parallel, with figures and report.md");
  command->add_option("--out", arguments->out, "Output directory (default: results/paper)");
  command->add_flag("--overwrite", arguments->study.overwrite,
                    "Replace a study already in the output directory (study.json, cases/)");
  command->add_option("--set", arguments->study.overrides,
                      "Override a value in every case, e.g. --set hub.mass=2");
  command->add_option("--end", arguments->study.end,
                      "Simulated duration of each case [s] (default 5)");
  command->add_option("--nodes", arguments->study.nodes,
                      "Finite-difference nodes (default 21, as the paper)");
  command->add_option("--modes", arguments->study.modes,
                      "Assumed modes of the paper variant (default 1)");
  command->add_option("--step", arguments->study.step,
                      "Integration step [s] (default: automatic per discretization)");
  command->add_option("--output-interval", arguments->study.output_interval,
                      "Time between output rows [s] (default 0.001)");
  command->add_option("--jobs", arguments->study.jobs,
                      "Cases run in parallel (default: the machine's cores)");
  command->add_flag("--no-variants", arguments->no_variants, "Run only the twelve paper cases");
  command->add_option("--model", arguments->model,
                      "The model of every case (use another --out for each): paper (default; "
                      "flat plate, no stiffening), stiffened (with centrifugal stiffening) or "
                      "physical (stiffening, blade elements with BEMT inflow and tip loss)");
  command->add_flag("--stiffening", arguments->stiffening,
                    "The same as --model stiffened (the paper has no stiffening)");
  command->add_flag("!--no-report", arguments->report, "Skip the figures and report.md");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
