// Cost of the Riccati differential equation (riccati_differential.hpp, docs/model.md §16) on
// the SDRE controller's own Riccati problems (bench/data/<case>/riccati_t=0.5.json and the
// update one step later), against the algebraic solves of the same matrices in the same run:
//
//   care/<case>              solve_care (direct, the controller's options): X∞ from cold
//   warm/<case>              solve_care_newton from the previous update's X with its workspace:
//                            the SDRE controller's every-step call
//   x0/<case>/<T>            X(0) for the horizon T [ms] with Q_f = 0, automatic method (label:
//                            the method it took and the closed form's error estimate)
//   x0_closed/<case>/<T>     the same, closed form forced (its error estimate in the label)
//   x0_steps/<case>/<T>      the same, Hamiltonian steps forced
//   about/<case>/<T>         the closed form from an X∞ already known (riccati_differential_about):
//                            what a receding-horizon update adds to the warm CARE update
//
// Counters: ratio_to_care and ratio_to_warm, the mean time of one call over the median time of
// the direct and the warm solve measured in the same process before the benchmark.

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/care/riccati_differential.hpp"
#include "rotorbeam/io/care_json.hpp"

namespace {

using Eigen::MatrixXd;
using rotorbeam::CareOptions;
using rotorbeam::CareProblem;
using rotorbeam::CareResult;
using rotorbeam::CareWorkspace;
using rotorbeam::RiccatiDifferentialMethod;
using Clock = std::chrono::steady_clock;

/// The options of SdreController (as bench/riccati_benchmark.cpp).
CareOptions controller_options() {
  CareOptions options;
  options.tolerance = 1e-10;
  options.acceptable_residual = 1e-9;
  options.correction_tolerance = 1e-6;
  options.refine_converged = false;
  return options;
}

struct Case {
  CareProblem previous, current;  ///< consecutive control updates
  double care_seconds = 0;        ///< [s] median direct solve of `current`
  double warm_seconds = 0;        ///< [s] median warm update previous → current
};

const std::map<std::string, std::string> kNextFile = {{"am5", "riccati_t=0.501.json"},
                                                      {"fd11", "riccati_t=0.5005.json"},
                                                      {"fd21", "riccati_t=0.500143.json"}};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

const Case& case_named(const std::string& name) {
  static std::map<std::string, Case> cache;
  const auto found = cache.find(name);
  if (found != cache.end()) return found->second;
  const std::string directory = std::string(ROTORBEAM_SOURCE_DIR) + "/bench/data/" + name + "/";
  Case c;
  c.previous = rotorbeam::read_care_problem(directory + "riccati_t=0.5.json");
  c.current = rotorbeam::read_care_problem(directory + kNextFile.at(name));
  const CareOptions options = controller_options();
  const CareProblem& p = c.current;
  std::vector<double> cold, warm;
  CareWorkspace saved(p.num_states(), p.num_inputs());
  CareResult start, result;
  rotorbeam::solve_care(c.previous.A, c.previous.B, c.previous.R, c.previous.Q, options, saved,
                        start);
  for (int k = 0; k < 31; ++k) {
    CareWorkspace workspace(p.num_states(), p.num_inputs());
    auto begin = Clock::now();
    rotorbeam::solve_care(p.A, p.B, p.R, p.Q, options, workspace, result);
    cold.push_back(std::chrono::duration<double>(Clock::now() - begin).count());
    workspace = saved;
    MatrixXd X0 = start.X;
    begin = Clock::now();
    rotorbeam::solve_care_newton(p.A, p.B, p.R, p.Q, X0, options, workspace, result);
    warm.push_back(std::chrono::duration<double>(Clock::now() - begin).count());
  }
  c.care_seconds = median(cold);
  c.warm_seconds = median(warm);
  return cache.emplace(name, std::move(c)).first->second;
}

void set_ratios(benchmark::State& state, const Case& c, double seconds, long calls) {
  const double mean = seconds / static_cast<double>(std::max(1L, calls));
  state.counters["n"] = static_cast<double>(c.current.num_states());
  state.counters["care_us"] = c.care_seconds * 1e6;
  state.counters["warm_us"] = c.warm_seconds * 1e6;
  state.counters["ratio_to_care"] = mean / c.care_seconds;
  state.counters["ratio_to_warm"] = mean / c.warm_seconds;
}

void care_benchmark(benchmark::State& state, const std::string& name) {
  const Case& c = case_named(name);
  const CareProblem& p = c.current;
  CareWorkspace workspace(p.num_states(), p.num_inputs());
  CareResult result;
  for (auto _ : state) {
    rotorbeam::solve_care(p.A, p.B, p.R, p.Q, controller_options(), workspace, result);
    benchmark::DoNotOptimize(result.X.data());
  }
  state.counters["n"] = static_cast<double>(p.num_states());
  state.SetLabel(rotorbeam::to_string(result.method));
}

void warm_benchmark(benchmark::State& state, const std::string& name) {
  const Case& c = case_named(name);
  const CareProblem& p = c.current;
  CareWorkspace saved(p.num_states(), p.num_inputs());
  CareResult start, result;
  rotorbeam::solve_care(c.previous.A, c.previous.B, c.previous.R, c.previous.Q,
                        controller_options(), saved, start);
  CareWorkspace workspace = saved;
  MatrixXd X0 = start.X;
  for (auto _ : state) {
    workspace = saved;
    X0 = start.X;
    const auto begin = Clock::now();
    rotorbeam::solve_care_newton(p.A, p.B, p.R, p.Q, X0, controller_options(), workspace, result);
    benchmark::DoNotOptimize(result.X.data());
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - begin).count());
  }
  state.counters["n"] = static_cast<double>(p.num_states());
  state.SetLabel(rotorbeam::to_string(result.method));
}

void x0_benchmark(benchmark::State& state, const std::string& name, double horizon,
                  RiccatiDifferentialMethod method) {
  const Case& c = case_named(name);
  const CareProblem& p = c.current;
  const MatrixXd Qf = MatrixXd::Zero(p.num_states(), p.num_states());
  rotorbeam::RiccatiDifferentialOptions options;
  options.method = method;
  options.care = controller_options();
  rotorbeam::RiccatiDifferentialResult result;
  double seconds = 0;
  long calls = 0;
  try {
    for (auto _ : state) {
      const auto begin = Clock::now();
      result =
          rotorbeam::solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, horizon, {0.0}, options);
      benchmark::DoNotOptimize(result.X.front().data());
      seconds += std::chrono::duration<double>(Clock::now() - begin).count();
      ++calls;
    }
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
    return;
  }
  set_ratios(state, c, seconds, calls);
  state.counters["hamiltonian_steps"] = result.hamiltonian_steps;
  char label[128];
  std::snprintf(label, sizeof label, "%s, closed-form estimate %.2g",
                rotorbeam::to_string(result.method), result.closed_form_error_estimate);
  state.SetLabel(label);
}

void about_benchmark(benchmark::State& state, const std::string& name, double horizon) {
  const Case& c = case_named(name);
  const CareProblem& p = c.current;
  const CareResult care = rotorbeam::solve_care(p.A, p.B, p.R, p.Q, controller_options());
  const MatrixXd G = p.B * p.R.llt().solve(p.B.transpose());
  const MatrixXd Qf = MatrixXd::Zero(p.num_states(), p.num_states());
  rotorbeam::RiccatiDifferentialResult result;
  double seconds = 0;
  long calls = 0;
  for (auto _ : state) {
    const auto begin = Clock::now();
    result = rotorbeam::riccati_differential_about(p.A, G, p.Q, Qf, care.X, horizon, {0.0});
    benchmark::DoNotOptimize(result.X.front().data());
    seconds += std::chrono::duration<double>(Clock::now() - begin).count();
    ++calls;
  }
  set_ratios(state, c, seconds, calls);
  char label[96];
  std::snprintf(label, sizeof label, "closed-form estimate %.2g",
                result.closed_form_error_estimate);
  state.SetLabel(label);
}

void register_benchmarks() {
  for (const std::string name : {"am5", "fd11", "fd21"}) {
    benchmark::RegisterBenchmark(("care/" + name).c_str(), care_benchmark, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("warm/" + name).c_str(), warm_benchmark, name)
        ->Unit(benchmark::kMicrosecond)
        ->UseManualTime();
    for (const double horizon : {0.1, 1.0, 10.0}) {  // [s]
      const std::string suffix = "/" + name + "/" + std::to_string(std::lround(horizon * 1000));
      benchmark::RegisterBenchmark(("x0" + suffix).c_str(), x0_benchmark, name, horizon,
                                   RiccatiDifferentialMethod::automatic)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("x0_closed" + suffix).c_str(), x0_benchmark, name, horizon,
                                   RiccatiDifferentialMethod::closed_form)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("x0_steps" + suffix).c_str(), x0_benchmark, name, horizon,
                                   RiccatiDifferentialMethod::hamiltonian_steps)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("about" + suffix).c_str(), about_benchmark, name, horizon)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
