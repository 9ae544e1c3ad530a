// rotorbeam campbell CONFIG.toml --speeds A:B:N [--modes K] [--out DIR]: the rotating beam's
// frequencies against the hub speed, the crossings with the per-revolution lines, and the
// figure (docs/model.md (D63)).

#include <iostream>

#include "commands.hpp"
#include "rotorbeam/analysis/campbell.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/config/number_list.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/analysis_files.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/progress_display.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct CampbellArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string speeds;
  int modes = 3;
  int harmonics = 6;
  std::string out;
  bool overwrite = false;
  bool plot = true;
  bool compare_stiffening = false;
  bool quiet = false;
};

void run(const CampbellArguments& arguments) {
  const RunConfig config = load_run_config(arguments.config_path, arguments.overrides);
  for (const std::string& warning : config.warnings)
    std::cerr << "rotorbeam: warning: " << warning << '\n';
  CampbellOptions options;
  options.speeds = parse_number_list(arguments.speeds, "--speeds");
  options.num_modes = arguments.modes;
  options.max_harmonic = arguments.harmonics;
  const auto system = make_discretization(config.parameters, config.discretization);
  options.validate(system->num_beam_coordinates());  // bad input before any file
  const std::filesystem::path directory =
      arguments.out.empty() ? "results/" + config.name + "-campbell" : arguments.out;
  prepare_analysis_directory(
      directory, {"campbell.csv", "campbell.json", "campbell_compare.csv", "campbell.png"},
      arguments.overwrite);

  options.stop_requested = &stop_on_signals();
  ProgressDisplay display(progress_style_for(stderr, arguments.quiet), stderr, "campbell");
  options.progress = [&display](std::size_t done, std::size_t total) {
    display.update_count(done, total, "speeds");
  };
  const CampbellDiagram diagram = campbell_diagram(*system, options);
  nlohmann::json summary = to_json(diagram);
  summary["status"] = diagram.interrupted ? "interrupted" : "ok";
  summary["method"] = to_string(system->method());
  summary["centrifugal_stiffening"] = config.parameters.centrifugal_stiffening;
  summary["configuration"] = config.to_json();
  bool compare_interrupted = false;
  if (arguments.compare_stiffening && !diagram.interrupted) {
    Parameters other = config.parameters;
    other.centrifugal_stiffening = !other.centrifugal_stiffening;
    const auto other_system = make_discretization(other, config.discretization);
    const CampbellDiagram compare = campbell_diagram(*other_system, options);
    write_text_atomically(directory / "campbell_compare.csv", campbell_csv(compare));
    summary["compare"] = to_json(compare);
    summary["compare"]["centrifugal_stiffening"] = other.centrifugal_stiffening;
    compare_interrupted = compare.interrupted;
    if (compare_interrupted) summary["status"] = "interrupted";
  }
  display.finish();
  write_text_atomically(directory / "campbell.csv", campbell_csv(diagram));
  write_json_atomically(directory / "campbell.json", summary);
  if (compare_interrupted) {
    throw RunError(
        "interrupted in the comparison diagram; the diagram and the comparison's "
        "speeds done are in " +
        directory.string());
  }
  if (diagram.interrupted) {
    throw RunError("interrupted after " + std::to_string(diagram.speeds.size()) + " of " +
                   std::to_string(options.speeds.size()) + " speeds; those are in " +
                   directory.string());
  }
  if (arguments.plot)
    run_python_module("rotorbeam.plot", {"campbell", directory.string()}, "Campbell figure",
                      directory);
  std::cout << "rotorbeam campbell: " << diagram.crossings.size() << " crossings with 1P-"
            << options.max_harmonic << "P; files in " << directory.string() << '\n';
}

}  // namespace

void add_campbell_command(CLI::App& app) {
  auto arguments = std::make_shared<CampbellArguments>();
  CLI::App* command = app.add_subcommand("campbell",
                                         "Campbell diagram: beam frequencies against hub speed "
                                         "(hub held, air off), crossings with 1P…6P");
  command->add_option("config", arguments->config_path, "Configuration file (TOML)")->required();
  command->add_option("--speeds", arguments->speeds, "Hub speeds [rad/s]: A:B:N or a,b,c")
      ->required();
  command->add_option("--modes", arguments->modes, "Beam modes to keep (default 3)");
  command->add_option("--harmonics", arguments->harmonics,
                      "Per-revolution lines 1P … nP (default 6)");
  command->add_option("--out", arguments->out,
                      "Output directory (default: results/<config name>-campbell)");
  command->add_flag("--overwrite", arguments->overwrite,
                    "Replace the files of an earlier diagram there");
  command->add_flag(
      "--compare-stiffening", arguments->compare_stiffening,
      "Also compute the diagram with centrifugal stiffening switched the other way, and draw both");
  command->add_flag("!--no-plot", arguments->plot, "Skip campbell.png");
  command->add_flag("--quiet,-q", arguments->quiet, "No progress display");
  command->add_option("--set", arguments->overrides, "Override a configuration value (repeatable)");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
