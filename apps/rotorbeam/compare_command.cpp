// rotorbeam compare-controllers CONFIG --out DIR [--set ...] [--overwrite] [--no-figure]: the
// SDRE, the gain-scheduled LQR and the finite-horizon controller on the same manoeuvre
// (docs/control.md): each run's files in DIR/<mode>/, the table DIR/comparison.csv and
// DIR/comparison.md, and the figure DIR/comparison.png (python3 -m rotorbeam.plot compare).
//
// The manoeuvre is the configuration's: the spin-up to control.omega_ref (control.ramp_time),
// and with control.inputs = "force+torque" the climb-rate step control.climb_rate_ref from
// control.climb_start to control.climb_end, then hover. Each mode gets the configuration's keys;
// the scheduled LQR without control.schedule_speeds gets a grid over its reference, the
// finite-horizon controller without control.horizon or control.final_time a receding horizon
// of kDefaultHorizon.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/file_manifest.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

constexpr double kDefaultHorizon = 0.5;  ///< [s] receding horizon when the config gives none
constexpr int kDefaultGridSpeeds = 6;    ///< speeds of the default schedule

struct CompareArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out;
  bool overwrite = false;
  bool figure = true;
  bool quiet = false;
};

const std::vector<ControlMode> kCompared = {ControlMode::sdre, ControlMode::lqr_scheduled,
                                            ControlMode::finite_horizon};
const std::vector<std::string> kTableFiles = {"comparison.csv", "comparison.md", "comparison.png"};

std::string format_number(double value) { return fmt::format("{:.6g}", value); }

std::string setting(const std::string& key, const std::string& value) { return key + "=" + value; }

/// The speeds of the default schedule: the reference's range (from θ̇(0) along a ramp, ω_d for
/// a step, then from ω_d/4, where the measured speed spends the start of a spin-up) to 1.1 ω_d.
std::string default_schedule(const RunConfig& base) {
  const ControlOptions& c = base.control;
  const double high = 1.1 * c.omega_ref;
  const double low =
      c.ramp_time > 0.0 ? std::min(base.initial.angular_velocity, c.omega_ref) : 0.25 * c.omega_ref;
  std::string list = "[";
  for (int k = 0; k < kDefaultGridSpeeds; ++k) {
    const double speed = low + (high - low) * k / (kDefaultGridSpeeds - 1);
    list += (k == 0 ? "" : ", ") + fmt::format("{:.17g}", speed);
  }
  return list + "]";
}

/// The configuration of each compared mode: the file, --set, then the mode (and its defaults).
std::vector<RunConfig> compared_configs(const CompareArguments& arguments) {
  const RunConfig base = load_run_config(arguments.config_path, arguments.overrides);
  if (base.control.omega_ref <= 0.0) {
    throw InputError("control.omega_ref = " + format_number(base.control.omega_ref) +
                     " rad/s: the comparison spins the rotor up to a positive ω_d");
  }
  std::vector<RunConfig> configs;
  for (const ControlMode mode : kCompared) {
    std::vector<std::string> settings = arguments.overrides;
    settings.push_back(setting("control.mode", std::string("\"") + to_string(mode) + "\""));
    if (mode == ControlMode::lqr_scheduled && base.control.schedule_speeds.empty())
      settings.push_back(setting("control.schedule_speeds", default_schedule(base)));
    if (mode == ControlMode::finite_horizon && base.control.horizon == 0.0 &&
        base.control.final_time == 0.0)
      settings.push_back(setting("control.horizon", format_number(kDefaultHorizon)));
    RunConfig config = load_run_config(arguments.config_path, settings);
    check_runnable(config);
    configs.push_back(std::move(config));
  }
  return configs;
}

/// What the table needs of a run, gathered row by row.
class Metrics final : public Recorder {
 public:
  Metrics(const RunConfig& config, const Dynamics& plant) : config_(config), plant_(plant) {}

  void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u) override {
    const ControlOptions& c = config_.control;
    const double speed_error = x[state_index::kAngularVelocity] - reference_speed(t);
    const double climb_error = x[state_index::kClimbRate] - c.climb_rate_reference(t);
    const double height_error =
        x[state_index::kHeight] - config_.initial.height - c.height_reference_offset(t);
    ++rows_;
    speed_square_ += speed_error * speed_error;
    climb_square_ += climb_error * climb_error;
    if (t >= settle_time()) {
      speed_max_ = std::max(speed_max_, std::abs(speed_error));
      climb_square_settled_ += climb_error * climb_error;
      ++rows_settled_;
    }
    height_final_ = height_error;
    torque_max_ = std::max(torque_max_, std::abs(u[input_index::kTorque]));
    force_max_ = std::max(force_max_, std::abs(u[input_index::kForce]));
    tip_max_ = std::max(tip_max_, std::abs(plant_.deflection(x, config_.parameters.length)));
  }

  /// The spin-up is over one second after the ramp: the settled errors are taken from then on.
  double settle_time() const { return config_.control.ramp_time + 1.0; }
  double speed_rms() const { return rows_ > 0 ? std::sqrt(speed_square_ / rows_) : 0.0; }
  double climb_rms() const { return rows_ > 0 ? std::sqrt(climb_square_ / rows_) : 0.0; }
  double speed_max() const { return speed_max_; }
  double climb_rms_settled() const {
    return rows_settled_ > 0 ? std::sqrt(climb_square_settled_ / rows_settled_) : 0.0;
  }
  double height_final() const { return height_final_; }
  double torque_max() const { return torque_max_; }
  double force_max() const { return force_max_; }
  double tip_max() const { return tip_max_; }

 private:
  double reference_speed(double t) const {
    const ControlOptions& c = config_.control;
    if (c.ramp_time <= 0.0 || t >= c.ramp_time) return c.omega_ref;
    const double start = config_.initial.angular_velocity;
    return start + (c.omega_ref - start) * t / c.ramp_time;
  }

  const RunConfig& config_;
  const Dynamics& plant_;
  long rows_ = 0, rows_settled_ = 0;
  double speed_square_ = 0, climb_square_ = 0, speed_max_ = 0, climb_square_settled_ = 0;
  double height_final_ = 0;
  double torque_max_ = 0, force_max_ = 0, tip_max_ = 0;
};

struct Row {
  std::string mode;
  std::string status;
  double speed_rms = 0, speed_max = 0, climb_rms = 0, climb_rms_settled = 0, height_final = 0;
  double torque_max = 0, force_max = 0, tip_max = 0;
  double solver_us = 0;  ///< [µs] gain computation per control update
  long updates = 0;
  double real_time_factor = 0;
};

/// [µs] per update of what computes the gain: the Riccati solve (SDRE), the Riccati solve and
/// X(0) of the differential equation (finite horizon), the interpolation (scheduled LQR).
double solver_microseconds(const nlohmann::json& controller) {
  const double updates = std::max(1.0, controller.value("updates", 0.0));
  double seconds = controller.value("solver_seconds", 0.0);
  if (controller.contains("finite_horizon"))
    seconds += controller["finite_horizon"].value("rde_seconds", 0.0);
  if (controller.contains("schedule")) seconds = controller["schedule"].value("gain_seconds", 0.0);
  return 1e6 * seconds / updates;
}

Row run_mode(const RunConfig& config, const std::filesystem::path& directory,
             const std::atomic<bool>& stop) {
  const std::unique_ptr<HubBeamSystem> plant =
      make_discretization(config.parameters, config.discretization);
  Metrics metrics(config, *plant);
  RunHooks hooks;
  hooks.stop_requested = &stop;
  hooks.also_record = &metrics;
  const RunOutcome outcome = run_case(config, directory, hooks);
  Row row;
  row.mode = to_string(config.control.mode);
  row.status = to_string(outcome.simulation.status);
  row.speed_rms = metrics.speed_rms();
  row.speed_max = metrics.speed_max();
  row.climb_rms = metrics.climb_rms();
  row.climb_rms_settled = metrics.climb_rms_settled();
  row.height_final = metrics.height_final();
  row.torque_max = metrics.torque_max();
  row.force_max = metrics.force_max();
  row.tip_max = metrics.tip_max();
  row.solver_us = solver_microseconds(outcome.summary["controller"]);
  row.updates = outcome.simulation.controller_updates;
  row.real_time_factor = outcome.summary["timing"].value("real_time_factor", 0.0);
  return row;
}

std::string csv_table(const std::vector<Row>& rows) {
  std::string text =
      "mode,status,speed_error_rms_rad_s,speed_error_max_rad_s,climb_error_rms_m_s,"
      "climb_error_rms_settled_m_s,final_height_error_m,peak_torque_Nm,peak_force_N,peak_tip_"
      "deflection_m,"
      "solver_us_per_update,updates,real_time_factor\n";
  for (const Row& r : rows) {
    text += fmt::format(
        "{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g}\n", r.mode,
        r.status, r.speed_rms, r.speed_max, r.climb_rms, r.climb_rms_settled, r.height_final,
        r.torque_max, r.force_max, r.tip_max, r.solver_us, r.updates, r.real_time_factor);
  }
  return text;
}

std::string manoeuvre_text(const RunConfig& c) {
  const ControlOptions& o = c.control;
  std::string text = fmt::format(
      "spin-up from θ̇(0) = {:g} rad/s to ω_d = {:g} rad/s ({})", c.initial.angular_velocity,
      o.omega_ref,
      o.ramp_time > 0.0 ? fmt::format("ramp of {:g} s", o.ramp_time) : std::string("step"));
  if (o.inputs == ControlInputs::torque) {
    text +=
        "; inputs: torque alone, so the climb rate is not controlled (the climb columns "
        "measure ḣ against hover, not a tracking error)";
  } else if (o.climb_rate_ref != 0.0) {
    text += fmt::format("; climb-rate step ḣ_d = {:g} m/s from {:g} s", o.climb_rate_ref,
                        o.climb_start);
    text += o.climb_end > 0.0 ? fmt::format(" to {:g} s, then hover", o.climb_end)
                              : std::string(" to the end");
  } else {
    text += "; force+torque holding the hover height (no climb step: control.climb_rate_ref = 0)";
  }
  return text + fmt::format("; {:g} s", c.time.end);
}

std::string markdown_table(const std::vector<Row>& rows, const std::vector<RunConfig>& configs) {
  const RunConfig& c = configs.front();
  const std::string method = c.discretization.method == DiscretizationMethod::finite_difference
                                 ? fmt::format("FD N = {}", c.discretization.nodes)
                                 : fmt::format("AM n = {}", c.discretization.modes);
  std::string text = "# Controller comparison\n\n";
  text += fmt::format("{}, α = {:g}°, inputs {}; {}.\n\n", method,
                      c.parameters.angle_of_attack * 180.0 / std::numbers::pi,
                      to_string(c.control.inputs), manoeuvre_text(c));
  const RunConfig& lqr = configs[1];
  const RunConfig& fh = configs[2];
  std::string speeds;
  for (double s : lqr.control.schedule_speeds)
    speeds += (speeds.empty() ? "" : ", ") + format_number(s);
  text += fmt::format(
      "Scheduled LQR grid: [{}] rad/s. Finite horizon: {}; Q_f = {:g} Q.\n\n", speeds,
      fh.control.horizon > 0.0 ? fmt::format("receding, T = {:g} s", fh.control.horizon)
                               : fmt::format("fixed time, t_f = {:g} s", fh.control.final_time),
      fh.control.q_final_scale);
  text += "| mode | status | speed error RMS [rad/s] | speed error max after t = " +
          format_number(c.control.ramp_time + 1.0) +
          " s [rad/s] | climb error RMS [m/s] | climb error RMS from then on [m/s] | final height "
          "error "
          "[m] | peak "
          "torque [N·m] | peak force [N] | peak tip deflection [m] | solver per update [µs] | "
          "real-time factor |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    text += fmt::format(
        "| {} | {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | "
        "{:.4g} | {:.3g} | {:.3g} |\n",
        r.mode, r.status, r.speed_rms, r.speed_max, r.climb_rms, r.climb_rms_settled,
        r.height_final, r.torque_max, r.force_max, r.tip_max, r.solver_us, r.real_time_factor);
  }
  text +=
      "\nErrors against the reference ω_d(t), ḣ_d(t), h_d(t) at the output rows (with torque "
      "alone, ḣ and h are not controlled and are measured against hover at h(0)). Solver per "
      "update: the Riccati solve (sdre), the Riccati solve and X(0) of the Riccati differential "
      "equation (finite-horizon), the gain interpolation (lqr-scheduled), in wall time. Each "
      "run's files are in <mode>/.\n";
  return text;
}

/// Refuses a directory that holds a comparison unless --overwrite, which removes it first.
void prepare(const std::filesystem::path& directory, bool overwrite) {
  std::vector<std::string> owned = kTableFiles;
  for (const ControlMode mode : kCompared) {
    const std::vector<std::string> names = run_output_names(std::string(to_string(mode)) + "/");
    owned.insert(owned.end(), names.begin(), names.end());
  }
  if (!overwrite) {
    for (const std::string& name : owned) {
      if (name.find('*') == std::string::npos && std::filesystem::exists(directory / name)) {
        throw InputError("--out \"" + directory.string() + "\" already holds a comparison (" +
                         name + "); give --overwrite to replace it, or another --out");
      }
    }
  } else if (std::filesystem::is_directory(directory)) {
    const std::string note =
        owned_files_note(directory, remove_owned_files(directory, owned), "compare-controllers");
    if (!note.empty()) std::cerr << "rotorbeam: note: " << note << '\n';
  }
  for (const ControlMode mode : kCompared)
    prepare_output_directory(directory / to_string(mode), overwrite);
}

void run(const CompareArguments& arguments) {
  if (arguments.out.empty()) throw InputError("--out DIR is required: where the comparison goes");
  const std::vector<RunConfig> configs = compared_configs(arguments);  // bad input: nothing written
  for (const std::string& warning : configs.front().warnings)
    std::cerr << "rotorbeam: warning: " << warning << '\n';
  const std::filesystem::path directory(arguments.out);
  prepare(directory, arguments.overwrite);
  const std::set<std::string> before = list_output_files(directory);
  FileManifest manifest(directory, "compare-controllers");
  for (const std::string& name : {kTableFiles[0], kTableFiles[1]}) manifest.add(name);
  manifest.write(false);
  const std::atomic<bool>& stop = stop_on_signals();
  std::vector<Row> rows;
  for (const RunConfig& config : configs) {
    const std::string mode = to_string(config.control.mode);
    if (!arguments.quiet) std::cerr << "rotorbeam compare-controllers: " << mode << " …\n";
    try {
      rows.push_back(run_mode(config, directory / mode, stop));
    } catch (const RunError&) {
      manifest.add_new(before);
      manifest.write(true);
      throw;
    }
    if (!arguments.quiet) {
      std::cerr << fmt::format(
          "  {}: speed error RMS {:.4g} rad/s, peak torque {:.4g} N·m, "
          "{:.3g} µs per update\n",
          rows.back().status, rows.back().speed_rms, rows.back().torque_max, rows.back().solver_us);
    }
    if (stop.load()) break;
  }
  write_text_atomically(directory / "comparison.csv", csv_table(rows));
  write_text_atomically(directory / "comparison.md", markdown_table(rows, configs));
  manifest.add_new(before);
  manifest.write(!arguments.figure);
  if (arguments.figure) {
    const std::set<std::string> before_figure = list_output_files(directory);
    try {
      run_python_module("rotorbeam.plot", {"compare", directory.string()}, "comparison figure",
                        directory);
    } catch (const RunError&) {
      manifest.add_new(before_figure);
      manifest.write(true);
      throw;
    }
    manifest.add_new(before_figure);
    manifest.write(true);
  }
  std::cout << "rotorbeam compare-controllers: table in " << (directory / "comparison.md").string()
            << '\n';
  if (stop.load()) throw RunError("interrupted; the finished runs keep their files");
  for (const Row& r : rows) {
    if (r.status != to_string(SimulationStatus::ok))
      throw RunError("the " + r.mode + " run did not finish (" + r.status + "; see " + r.mode +
                     "/summary.json)");
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto arguments = std::make_shared<CompareArguments>();
  CLI::App* command = app.add_subcommand(
      "compare-controllers",
      "Run the SDRE, the gain-scheduled LQR and the finite-horizon controller on the same "
      "manoeuvre: each run in DIR/<mode>/, comparison.csv, comparison.md and comparison.png");
  command->add_option("config", arguments->config_path, "Configuration file (TOML)")->required();
  command->add_option("--out", arguments->out, "Output directory")->required();
  command->add_option("--set", arguments->overrides,
                      "Override a configuration value in every run (repeatable)");
  command->add_flag("--overwrite", arguments->overwrite,
                    "Replace a comparison already in the output directory");
  command->add_flag("!--no-figure", arguments->figure, "Skip comparison.png");
  command->add_flag("--quiet,-q", arguments->quiet, "No progress lines");
  command->callback([arguments] { run(*arguments); });
}

}  // namespace rotorbeam::cli
