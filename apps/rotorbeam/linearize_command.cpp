// rotorbeam linearize CONFIG.toml [--speed Ω] [--out DIR]: the hover trim at Ω with the hub
// held, A = ∂f/∂x and B = ∂f/∂u there, and the eigenvalues of the open loop (torque held) and
// of the closed loop with the SDRE gain frozen at trim (docs/model.md (D64)).

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "rotorbeam/analysis/linearization.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/analysis_files.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

struct LinearizeArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::optional<double> speed;
  std::string out;
  bool overwrite = false;
  bool plot = true;
};

void print_modes(const char* title, const std::vector<LinearMode>& modes) {
  std::cout << title << '\n'
            << fmt::format("  {:>24}  {:>12}  {:>10}  {}\n", "eigenvalue [1/s]", "f [Hz]", "zeta",
                           "mode");
  for (const LinearMode& m : modes) {
    std::cout << fmt::format("  {:>11.5g} {:>+11.5g}i  {:>12.6g}  {:>10.4g}  {}\n",
                             m.eigenvalue.real(), m.eigenvalue.imag(), m.frequency_hz,
                             m.damping_ratio, m.label);
  }
}

void run(const LinearizeArguments& arguments) {
  const RunConfig config = load_run_config(arguments.config_path, arguments.overrides);
  for (const std::string& warning : config.warnings)
    std::cerr << "rotorbeam: warning: " << warning << '\n';
  const double speed = arguments.speed.value_or(config.control.omega_ref);
  if (!std::isfinite(speed) || speed < 0.0) {
    throw InputError(fmt::format("--speed = {:g} rad/s: must be finite and >= 0", speed));
  }
  const auto plant = make_discretization(config.parameters, config.discretization);
  const std::filesystem::path directory =
      arguments.out.empty() ? "results/" + config.name + "-linearize" : arguments.out;
  prepare_analysis_directory(directory, {"linearization.json", "stability.png"},
                             arguments.overwrite);
  // The closed loop uses the [control] weights whatever control.mode says.
  const Linearization lin = linearize(*plant, speed, &config.control);
  nlohmann::json out = to_json(lin);
  out["method"] = to_string(plant->method());
  out["configuration"] = config.to_json();
  write_json_atomically(directory / "linearization.json", out);
  std::cout << fmt::format(
      "rotorbeam linearize: {} at {:g} rad/s, hub held by F* = {:.6g} N, T* = {:.6g} N·m\n",
      to_string(plant->method()), speed, lin.trim.force, lin.trim.torque);
  print_modes("open loop (torque held at T*):", lin.open_loop);
  print_modes("closed loop (SDRE gain frozen at trim):", lin.closed_loop);
  if (arguments.plot)
    run_python_module("rotorbeam.plot", {"stability", directory.string()}, "stability figure",
                      directory);
  std::cout << "rotorbeam linearize: files in " << directory.string() << '\n';
}

}  // namespace

void add_linearize_command(CLI::App& app) {
  auto arguments = std::make_shared<LinearizeArguments>();
  CLI::App* command = app.add_subcommand("linearize",
                                         "Linearize about the hover trim: A, B, and the open- and "
                                         "closed-loop eigenvalues (frequency, damping)");
  command->add_option("config", arguments->config_path, "Configuration file (TOML)")->required();
  command->add_option("--speed", arguments->speed,
                      "Hub speed of the trim [rad/s] (default: control.omega_ref)");
  command->add_option("--out", arguments->out,
                      "Output directory (default: results/<config name>-linearize)");
  command->add_flag("--overwrite", arguments->overwrite,
                    "Replace the files of an earlier linearization there");
  command->add_flag("!--no-plot", arguments->plot, "Skip stability.png");
  command->add_option("--set", arguments->overrides, "Override a configuration value (repeatable)");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
