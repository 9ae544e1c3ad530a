// Cost of the controller modes of docs/control.md along a real closed loop: the spin-up of
// examples/finite_difference.toml (FD N = 21, the paper's SDRE weights), after 0.25 s of
// simulated time, each iteration one control update and one RK4 step.
//
//   update/<mode>/<case>       the control update alone (manual time: the update's CPU time; the
//                              RK4 step is not timed)
//   closed_loop/<mode>/<case>  the update and the RK4 step: `real_time_factor` is simulated
//                              seconds per CPU second (wall_real_time_factor: per wall-clock
//                              second, which a loaded machine makes smaller); the restarts
//                              (a new controller, its design, the spin-up) are not timed
//
// Modes: sdre (warm Newton–Kleinman every update), finite-horizon receding (T = 0.1 s, 0.5 s)
// and fixed time (t_f = 2 s), lqr-scheduled (grid 0, 10, …, 90 rad/s). Cases: fd21 (the plant
// and the controller FD N = 21), fd21_am2 (FD N = 21 plant, a two-mode controller model).
// Counter ratio_to_sdre: the mean update over the SDRE's mean update on the same case, both in
// CPU time, measured in the same process (300 updates of the same loop, before the first
// benchmark of the case).

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <chrono>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"
#include "rotorbeam/study/run.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kSourceDir = ROTORBEAM_SOURCE_DIR;

const std::map<std::string, std::vector<std::string>> kModes = {
    {"sdre", {"control.mode=sdre"}},
    {"finite_horizon_T100ms", {"control.mode=finite-horizon", "control.horizon=0.1"}},
    {"finite_horizon_T500ms", {"control.mode=finite-horizon", "control.horizon=0.5"}},
    {"finite_horizon_tf2s", {"control.mode=finite-horizon", "control.final_time=2"}},
    {"lqr_scheduled",
     {"control.mode=lqr-scheduled", "control.schedule_speeds=[0,10,20,30,40,50,60,70,80,90]"}},
};

const std::map<std::string, std::vector<std::string>> kCases = {
    {"fd21", {"discretization.nodes=21"}},
    {"fd21_am2",
     {"discretization.nodes=21", "control.model.method=assumed-modes", "control.model.modes=2"}},
};

rotorbeam::RunConfig case_config(const std::string& mode, const std::string& name) {
  std::vector<std::string> overrides = kCases.at(name);
  const std::vector<std::string>& settings = kModes.at(mode);
  overrides.insert(overrides.end(), settings.begin(), settings.end());
  return rotorbeam::load_run_config(kSourceDir + "/examples/finite_difference.toml", overrides);
}

/// [s] CPU time of this thread: on a machine shared with other builds the wall time of an update
/// includes the time other processes held the core, its CPU time does not.
double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// The closed loop, run past its start; restarted when it reaches kEnd.
struct ClosedLoop {
  static constexpr double kStart = 0.25;  ///< [s] spin-up before timing
  static constexpr double kEnd = 1.0;     ///< [s] then start again
  ClosedLoop(const std::string& mode, const std::string& name)
      : config(case_config(mode, name)),
        plant(rotorbeam::make_discretization(config.parameters, config.discretization)),
        integrator(rotorbeam::make_integrator(rotorbeam::IntegratorKind::rk4, *plant)),
        h(rotorbeam::resolve_timing(*plant, *integrator, config.time).step),
        u(rotorbeam::input_index::kCount) {
    restart();
  }
  void restart() {
    x = rotorbeam::initial_state(*plant, config.initial);
    controller = rotorbeam::make_controller(config, *plant, {});
    step = 0;
    while (step * h < kStart) advance();
  }
  /// One update and one step; returns the update's CPU time [s].
  double advance() {
    if (step * h >= kEnd) restart();
    const double begin = thread_cpu_seconds();
    controller->update(step * h, x, u);
    const double seconds = thread_cpu_seconds() - begin;
    integrator->step(u, h, x);
    ++step;
    return seconds;
  }
  rotorbeam::RunConfig config;
  std::unique_ptr<rotorbeam::HubBeamSystem> plant;
  std::unique_ptr<rotorbeam::Integrator> integrator;
  double h;
  Eigen::VectorXd x, u;
  std::unique_ptr<rotorbeam::Controller> controller;
  long step = 0;
};

/// [s] the SDRE's mean update on `name`, once per process.
double sdre_update_seconds(const std::string& name) {
  static std::map<std::string, double> cache;
  if (const auto found = cache.find(name); found != cache.end()) return found->second;
  ClosedLoop loop("sdre", name);
  double seconds = 0;
  constexpr int kUpdates = 300;
  for (int k = 0; k < kUpdates; ++k) seconds += loop.advance();
  return cache[name] = seconds / kUpdates;
}

void update_benchmark(benchmark::State& state, const std::string& mode, const std::string& name) {
  const double reference = sdre_update_seconds(name);
  ClosedLoop loop(mode, name);
  double seconds = 0;
  long updates = 0;
  for (auto _ : state) {
    const double update = loop.advance();
    state.SetIterationTime(update);
    seconds += update;
    ++updates;
  }
  if (!loop.x.allFinite()) state.SkipWithError("the closed loop diverged");
  state.counters["sdre_us"] = reference * 1e6;
  state.counters["ratio_to_sdre"] = seconds / static_cast<double>(updates) / reference;
}

void closed_loop_benchmark(benchmark::State& state, const std::string& mode,
                           const std::string& name) {
  ClosedLoop loop(mode, name);
  double wall = 0;  // [s] of the timed steps
  for (auto _ : state) {
    if (loop.step * loop.h >= ClosedLoop::kEnd) {  // a new controller and spin-up: not timed
      state.PauseTiming();
      loop.restart();
      state.ResumeTiming();
    }
    const auto begin = Clock::now();
    loop.advance();
    wall += std::chrono::duration<double>(Clock::now() - begin).count();
  }
  if (!loop.x.allFinite()) state.SkipWithError("the closed loop diverged");
  state.counters["step_us"] = loop.h * 1e6;
  // Simulated seconds per CPU second (> 1: faster than real time).
  state.counters["real_time_factor"] =
      benchmark::Counter(loop.h, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["wall_real_time_factor"] = loop.h * static_cast<double>(state.iterations()) / wall;
}

void register_benchmarks() {
  for (const auto& [name, settings] : kCases) {
    for (const auto& [mode, mode_settings] : kModes) {
      benchmark::RegisterBenchmark(("update/" + mode + "/" + name).c_str(), update_benchmark, mode,
                                   name)
          ->Unit(benchmark::kMicrosecond)
          ->UseManualTime();
      benchmark::RegisterBenchmark(("closed_loop/" + mode + "/" + name).c_str(),
                                   closed_loop_benchmark, mode, name)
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
