// One case of a sweep (sweep.hpp): run, metrics, the outputs the spec keeps, the record.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/response_metrics.hpp"
#include "rotorbeam/study/run.hpp"
#include "rotorbeam/study/sweep.hpp"

namespace rotorbeam {

namespace {

constexpr int kRecordFormat = 1;

nlohmann::json optional_number(const std::optional<double>& value) {
  return value && std::isfinite(*value) ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// The metrics of sweep_metric_names(). The run's own figures cover every step, not only the
// output rows: they are used where they exist (as the paper's study does). The speed
// figures need a reference speed: null in open loop.
nlohmann::json case_metrics(const RunConfig& config, const Trace& trace,
                            const RunOutcome& outcome) {
  const nlohmann::json& summary = outcome.summary;
  const bool tracking = config.control.mode != ControlMode::open_loop;
  const ResponseMetrics m =
      response_metrics(trace, config.control.omega_ref, config.parameters.length);
  double peak_torque = m.peak_torque;
  if (summary["controller"].contains("max_abs_torque")) {
    peak_torque = summary["controller"]["max_abs_torque"].get<double>();
  }
  const auto when_tracking = [&](const std::optional<double>& value) {
    return tracking ? optional_number(value) : nlohmann::json(nullptr);
  };
  const bool rows = !trace.time.empty();
  return {
      {"final_speed", rows ? optional_number(m.final_speed) : nlohmann::json(nullptr)},
      {"final_speed_error_pct", rows ? when_tracking(m.final_speed_error_pct) : nullptr},
      {"rise_time", when_tracking(m.rise_time)},
      {"overshoot_pct", rows ? when_tracking(m.overshoot_pct) : nullptr},
      {"settling_time_2pct", when_tracking(m.settling_time)},
      {"peak_torque", optional_number(peak_torque)},
      {"max_tip_deflection", summary["max_tip_deflection"]},
      {"max_tip_over_length", summary["max_tip_deflection_over_length"]},
      {"final_height", rows ? optional_number(m.final_height) : nlohmann::json(nullptr)},
      {"final_climb_rate", rows ? optional_number(m.final_climb_rate) : nlohmann::json(nullptr)},
      {"end_time", outcome.simulation.end_time},
      {"wall_time", outcome.simulation.wall_time}};
}

// Written whole to a temporary file, then renamed over `path`: a reader (or a rerun after a
// kill) finds the old file or the new one, never a part. Unlike write_text_atomically there
// is no fsync, which costs milliseconds per case on a busy disk (7 ms here, 7 % of a 0.1 s
// case): a process that is killed loses nothing by it (the kernel still writes the page
// cache), and after a crash of the machine a record that is missing or empty does not parse,
// so that case simply runs again.
void write_without_sync(const std::filesystem::path& path, const std::string& text) {
  // The process's own temporary: two processes on one case never write one file.
  const std::filesystem::path temporary = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw RunError("writing \"" + temporary.string() + "\" failed");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw RunError("cannot rename \"" + temporary.string() + "\" to \"" + path.string() + "\"");
  }
}

// Keeps the header, every n-th data row and the last one.
void decimate_csv(const std::filesystem::path& path, int every) {
  std::ifstream in(path, std::ios::binary);
  std::string header, line, last;
  if (!std::getline(in, header)) return;
  std::string kept = header + "\n";
  bool last_kept = true;
  for (long row = 0; std::getline(in, line); ++row) {
    last_kept = row % every == 0;
    if (last_kept) kept += line + "\n";
    last = std::move(line);
  }
  if (!last_kept) kept += last + "\n";
  in.close();
  write_without_sync(path, kept);
}

void keep_outputs(const SweepOutputs& outputs, const std::filesystem::path& directory) {
  for (const auto& [name, keep] :
       {std::pair{"timeseries.csv", outputs.timeseries}, {"beam.csv", outputs.beam}}) {
    const std::filesystem::path path = directory / name;
    std::error_code error;
    if (!std::filesystem::exists(path, error)) continue;
    if (!keep) {
      std::filesystem::remove(path, error);
    } else if (outputs.decimate > 1) {
      decimate_csv(path, outputs.decimate);
    }
  }
}

std::filesystem::path record_path(const std::filesystem::path& directory, const std::string& id) {
  return directory / "cases" / id / "result.json";
}

}  // namespace

std::optional<nlohmann::json> read_case_record(const std::filesystem::path& directory,
                                               const std::string& id) {
  std::ifstream in(record_path(directory, id), std::ios::binary);
  if (!in) return std::nullopt;
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
  if (record.is_discarded() || !record.is_object() || record.value("format", 0) != kRecordFormat ||
      record.value("id", "") != id || !record.contains("status") || !record["status"].is_string() ||
      record["status"] == "interrupted" || !record.contains("metrics")) {
    return std::nullopt;
  }
  return record;
}

nlohmann::json run_sweep_case(const SweepSpec& spec, const SweepCase& sweep_case,
                              const std::filesystem::path& case_directory,
                              const std::atomic<bool>* stop, bool keep_all_files) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [key, value] : sweep_case.values) values[key] = value.json;
  nlohmann::json record = {{"format", kRecordFormat},
                           {"id", sweep_case.id},
                           {"values", values},
                           {"overrides", sweep_case.overrides(spec)},
                           {"status", "ok"},
                           {"message", ""},
                           {"warnings", nlohmann::json::array()}};
  nlohmann::json metrics = nlohmann::json::object();
  for (const std::string& name : sweep_metric_names()) metrics[name] = nullptr;
  // A rerun (--only, or after a crash) starts from a folder without a record.
  std::error_code ignored;
  std::filesystem::remove(case_directory / "result.json", ignored);
  prepare_output_directory(case_directory, true);
  try {
    if (!sweep_case.invalid.empty()) throw InputError(sweep_case.invalid);
    const RunConfig config = sweep_case_config(spec, sweep_case);
    const std::unique_ptr<HubBeamSystem> plant =
        make_discretization(config.parameters, config.discretization);
    Trace trace(plant.get());
    RunHooks hooks;
    hooks.stop_requested = stop;
    hooks.also_record = &trace;
    // Files the spec does not keep are not written (and deleted) at all; the record written
    // last marks the case complete, so summary.json needs no fsync (docs/sweeps.md).
    hooks.series_files = keep_all_files || spec.outputs.timeseries || spec.outputs.beam;
    hooks.sync_summary = false;
    const RunOutcome outcome = run_case(config, case_directory, hooks);
    record["status"] = to_string(outcome.simulation.status);
    record["message"] = outcome.simulation.message;
    record["warnings"] = config.warnings;
    metrics = case_metrics(config, trace, outcome);
  } catch (const InputError& error) {  // refused: the CLI's validation, or the step's bound
    record["status"] = "invalid";
    record["message"] = error.what();
  } catch (const RunError& error) {  // e.g. no stabilizing controller at the start
    record["status"] = "failed";
    record["message"] = error.what();
  } catch (const std::exception& error) {
    record["status"] = "error";
    record["message"] = error.what();
  }
  record["metrics"] = metrics;
  record["case_wall_time"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (record["status"] == "interrupted") return record;  // summary.json says so; no record
  if (!keep_all_files) keep_outputs(spec.outputs, case_directory);
  // Last: the case is complete.
  write_without_sync(case_directory / "result.json",
                     record.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return record;
}

}  // namespace rotorbeam
