// rotorbeam run CONFIG.toml [--set section.key=value]... [--out DIR] [--overwrite] [--quiet]
// [--plot]

#include <atomic>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/file_manifest.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/study/progress_display.hpp"
#include "rotorbeam/study/run.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct RunArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out;
  bool overwrite = false;
  std::string export_riccati;
  bool quiet = false;
  bool plot = false;
};

std::vector<double> parse_time_list(const std::string& text) {
  std::vector<double> times;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      std::size_t used = 0;
      times.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--export-riccati \"" + text +
                       "\": expected times in seconds separated by commas, e.g. 0,0.5,1");
    }
  }
  return times;
}

void run(const RunArguments& arguments) {
  RunConfig config = load_run_config(arguments.config_path, arguments.overrides);
  if (!arguments.export_riccati.empty()) {
    config.control.export_riccati_at = parse_time_list(arguments.export_riccati);
    config.control.validate();
  }
  for (const std::string& warning : config.warnings)
    std::cerr << "rotorbeam: warning: " << warning << '\n';
  const std::filesystem::path directory = arguments.out.empty()
                                              ? std::filesystem::path("results") / config.name
                                              : std::filesystem::path(arguments.out);
  check_runnable(config);  // bad input is reported before anything is written
  // --overwrite removes the files the manifest of the earlier run lists (its Riccati exports
  // and figures too), nothing else (file_manifest.hpp).
  std::vector<std::string> owned = run_output_names();
  owned.insert(owned.end(), {"figures/overview.png", "figures/beam.png"});
  if (arguments.overwrite && std::filesystem::is_directory(directory)) {
    const std::string note =
        owned_files_note(directory, remove_owned_files(directory, owned), "run");
    if (!note.empty()) std::cerr << "rotorbeam: note: " << note << '\n';
  }
  prepare_output_directory(directory, arguments.overwrite);
  const std::set<std::string> before = list_output_files(directory);  // the user's
  FileManifest manifest(directory, "run");
  for (const char* name : {"summary.json", "timeseries.csv", "beam.csv"}) manifest.add(name);
  manifest.write(false);

  // SIGTERM/SIGINT ask the time loop to stop at the next step: it writes summary.json with
  // status "interrupted" and the rows so far stay in the CSV files (exit status 1). A second
  // signal, if the loop does not get there (e.g. inside a long Riccati solve), ends the
  // process at once.
  const std::atomic<bool>& stop_requested = stop_on_signals();
  RunHooks hooks;
  hooks.stop_requested = &stop_requested;
  // Progress on stderr: rewritten in place on a terminal, a plain line every few seconds
  // in a pipe, nothing with --quiet.
  ProgressDisplay display(progress_style_for(stderr, arguments.quiet), stderr, "run",
                          config.control.mode == ControlMode::sdre ||
                              config.control.mode == ControlMode::finite_horizon);
  hooks.observer = [&display](const SimulationProgress& progress) { display.update(progress); };
  const RunOutcome outcome = [&] {
    try {
      return run_case(config, directory, hooks);
    } catch (const RunError&) {  // summary.json says why
      manifest.add_new(before);
      manifest.write(true);
      throw;
    }
  }();
  manifest.add_new(before);
  manifest.write(true);
  display.finish();
  std::cout << "rotorbeam: " << to_string(outcome.simulation.status) << ": simulated "
            << outcome.simulation.end_time << " s in " << outcome.simulation.wall_time
            << " s wall time; results in " << directory.string() << '\n';
  // The figures show a failed run too, up to where it stopped; the run's status decides
  // the exit status.
  if (arguments.plot) {
    const std::set<std::string> before_plot = list_output_files(directory);
    try {
      plot_run(directory, directory / "figures");
    } catch (const RunError&) {
      manifest.add_new(before_plot, "figures");
      manifest.write(true);
      throw;
    }
    manifest.add_new(before_plot, "figures");
    manifest.write(true);
  }
  if (!outcome.simulation.ok()) throw RunError(outcome.simulation.message);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto arguments = std::make_shared<RunArguments>();
  CLI::App* command = app.add_subcommand(
      "run", "Run one simulation and write timeseries.csv, beam.csv and summary.json");
  command->add_option("config", arguments->config_path, "Configuration file (TOML)")->required();
  command->add_option("--set", arguments->overrides,
                      "Override a configuration value, e.g. --set beam.alpha_deg=1 (repeatable)");
  command->add_option("--out", arguments->out,
                      "Output directory (default: results/<config name>/)");
  command->add_flag("--overwrite", arguments->overwrite,
                    "Replace results already in the output directory");
  command->add_option(
      "--export-riccati", arguments->export_riccati,
      "Write the SDRE controller's Riccati problem at these times [s], e.g. 0,0.5,1");
  command->add_flag("--quiet,-q", arguments->quiet, "No progress display");
  command->add_flag("--plot", arguments->plot,
                    "Draw the run's figures into <output directory>/figures (rotorbeam plot)");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
