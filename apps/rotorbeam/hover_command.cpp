// rotorbeam hover CONFIG [--pitch LIST | --pitch A:B:N] [--speed Ω] [--climb V] [--out DIR]:
// hover and axial-climb performance with the hub held (docs/model.md (D73)): thrust, torque,
// power, C_T, C_P, figure of merit and the spanwise inflow at each collective pitch; the hover
// speed and the steady climb rate.

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "rotorbeam/analysis/hover_sweep.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/config/number_list.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/study/progress_display.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct HoverArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string pitch;
  double speed = -1.0;
  double climb = 0.0;
  std::string out;
  bool overwrite = false;
  bool plot = true;
  bool quiet = false;
};

nlohmann::json vector_json(const Eigen::VectorXd& v, double scale = 1.0) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i] * scale);
  return a;
}

void run(const HoverArguments& arguments) {
  // SIGTERM/SIGINT stop between pitches: the files hold the pitches done, with status
  // "interrupted" (exit status 1); a second signal ends it at once.
  const std::atomic<bool>& stop = stop_on_signals();
  const RunConfig config = load_run_config(arguments.config_path, arguments.overrides);
  for (const std::string& warning : config.warnings)
    std::cerr << "rotorbeam: warning: " << warning << '\n';
  HoverSweepOptions options;
  options.pitches_deg = {config.parameters.angle_of_attack / kDegree};
  if (!arguments.pitch.empty()) options.pitches_deg = parse_number_list(arguments.pitch, "--pitch");
  if (arguments.speed != -1.0) options.angular_velocity = arguments.speed;
  options.climb_speed = arguments.climb;
  // Bad input before any file: the sweep checks its options and builds every pitch's model.
  const HoverSweep sweep(config.parameters, config.discretization, std::move(options));
  const std::filesystem::path directory =
      arguments.out.empty() ? "results/" + config.name + "-hover" : arguments.out;
  prepare_analysis_directory(directory, {"hover.csv", "hover.json", "hover.png"},
                             arguments.overwrite);

  // Each pitch is a hover-speed search and a trim: seconds for fine meshes and long lists.
  ProgressDisplay display(progress_style_for(stderr, arguments.quiet), stderr, "hover");
  const std::vector<HoverSweepPoint> points =
      sweep.run(&stop, [&display](std::size_t done, std::size_t total) {
        display.update_count(done, total, "pitches");
      });
  nlohmann::json summary;
  summary["configuration"] = config.to_json();
  summary["aerodynamics"] = sweep.system(0).aerodynamics().name();
  summary["climb_speed"] = arguments.climb;
  nlohmann::json points_json = nlohmann::json::array();
  std::ostringstream csv;
  csv << "pitch_deg,omega_rad_s,climb_m_s,hover_omega_rad_s,thrust_N,torque_Nm,power_W,CT,CP,"
         "figure_of_merit,tip_deflection_m,steady_climb_m_s\n";
  for (const HoverSweepPoint& row : points) {
    const HoverPoint& point = row.performance;
    csv << fmt::format(
        "{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},"
        "{:.10g},{:.10g},{:.10g}\n",
        row.pitch_deg, row.angular_velocity, arguments.climb, row.hover_angular_velocity,
        point.thrust, point.torque, point.power, point.thrust_coefficient, point.power_coefficient,
        point.figure_of_merit, point.tip_deflection, row.steady_climb_rate);
    const auto finite_or_null = [](double value) {
      return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
    };
    nlohmann::json j;
    j["pitch_deg"] = row.pitch_deg;
    j["omega"] = row.angular_velocity;
    j["hover_omega"] = finite_or_null(row.hover_angular_velocity);
    j["steady_climb_rate"] = finite_or_null(row.steady_climb_rate);
    j["thrust"] = point.thrust;
    j["torque"] = point.torque;
    j["power"] = point.power;
    j["CT"] = point.thrust_coefficient;
    j["CP"] = point.power_coefficient;
    j["CQ"] = point.power_coefficient;
    j["figure_of_merit"] = point.figure_of_merit;
    j["tip_deflection"] = point.tip_deflection;
    j["uniform_inflow"] = point.uniform_inflow;
    j["span"]["x"] = vector_json(point.stations);
    j["span"]["induced_velocity"] = vector_json(point.induced_velocity);
    j["span"]["inflow_angle_deg"] = vector_json(point.inflow_angle, 1.0 / kDegree);
    j["span"]["angle_of_attack_deg"] = vector_json(point.angle_of_attack, 1.0 / kDegree);
    j["span"]["lift_coefficient"] = vector_json(point.lift_coefficient);
    j["span"]["thrust_per_length"] = vector_json(point.thrust_per_length);
    j["span"]["deflection"] = vector_json(point.deflection);
    points_json.push_back(j);
  }
  display.finish();
  const std::size_t done = points.size();
  const bool interrupted = done < sweep.size();
  summary["status"] = interrupted ? "interrupted" : "ok";
  summary["pitches_done"] = done;
  summary["pitches_total"] = sweep.size();
  summary["points"] = points_json;
  write_text_atomically(directory / "hover.csv", csv.str());
  write_json_atomically(directory / "hover.json", summary);
  if (interrupted) {
    throw RunError("interrupted after " + std::to_string(done) + " of " +
                   std::to_string(sweep.size()) + " pitches; those are in " + directory.string());
  }
  if (arguments.plot)
    run_python_script("analysis_plots.py", {"hover", directory.string()}, "hover figure",
                      directory);
  std::cout << "rotorbeam hover: " << sweep.size() << " pitch" << (sweep.size() == 1 ? "" : "es")
            << "; files in " << directory.string() << '\n';
}

}  // namespace

void add_hover_command(CLI::App& app) {
  auto arguments = std::make_shared<HoverArguments>();
  CLI::App* command = app.add_subcommand(
      "hover",
      "Hover/climb performance with the hub held: thrust, power, C_T, C_P, figure of "
      "merit and spanwise inflow against collective pitch");
  command->add_option("config", arguments->config_path, "Configuration file (TOML)")->required();
  command->add_option("--pitch", arguments->pitch,
                      "Collective pitch α [deg]: A:B:N or a,b,c (default beam.alpha_deg)");
  command->add_option("--speed", arguments->speed,
                      "Spin rate Ω [rad/s] (default: each pitch's hover speed)");
  command->add_option("--climb", arguments->climb, "Climb speed V_c [m/s] (default 0)");
  command->add_option("--out", arguments->out,
                      "Output directory (default: results/<config name>-hover)");
  command->add_flag("--overwrite", arguments->overwrite, "Replace the files of an earlier run");
  command->add_flag("!--no-plot", arguments->plot, "Skip hover.png");
  command->add_flag("--quiet,-q", arguments->quiet, "No progress display");
  command->add_option("--set", arguments->overrides, "Override a configuration value (repeatable)");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
