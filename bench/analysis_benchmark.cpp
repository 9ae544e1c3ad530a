// Cost of the linear analyses (docs/model.md §11): one eigenproblem of the beam's size per
// speed, so a Campbell diagram of 200 speeds is a fraction of a second, not a simulation.
//   rotating_frequencies/<case>   one speed (the symmetric path for assumed modes, the real
//                                 non-symmetric one for finite differences)
//   campbell_200/<case>           the whole diagram: 200 speeds 0–200 rad/s, 3 modes, the
//                                 crossings with 1P–6P refined by root finding
//   linearize/<case>              trim, A, B, open- and closed-loop eigenvalues with labels

#include <benchmark/benchmark.h>

#include <memory>

#include "rotorbeam/analysis/campbell.hpp"
#include "rotorbeam/analysis/linearization.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace {

std::unique_ptr<rotorbeam::HubBeamSystem> make_system(bool finite_differences, int size) {
  // The paper's model (preset "paper"): the flat plate, no centrifugal stiffening.
  rotorbeam::DiscretizationOptions options;
  options.aerodynamics = rotorbeam::AerodynamicsKind::flat_plate;
  options.method = finite_differences ? rotorbeam::DiscretizationMethod::finite_difference
                                      : rotorbeam::DiscretizationMethod::assumed_modes;
  options.nodes = finite_differences ? size : 21;
  options.modes = finite_differences ? 1 : size;
  rotorbeam::Parameters parameters;
  parameters.centrifugal_stiffening = false;
  return rotorbeam::make_discretization(parameters, options);
}

void rotating_frequencies(benchmark::State& state, bool fd, int size) {
  const auto system = make_system(fd, size);
  rotorbeam::RotatingFrequencies solver(*system);
  double speed = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.squared_frequencies(speed).data());
    speed = speed < 200.0 ? speed + 1.0 : 0.0;
  }
}

void campbell_200(benchmark::State& state, bool fd, int size) {
  const auto system = make_system(fd, size);
  rotorbeam::CampbellOptions options;
  for (int i = 0; i < 200; ++i) options.speeds.push_back(200.0 * i / 199.0);
  options.num_modes = std::min(3, system->num_beam_coordinates());
  for (auto _ : state) {
    const rotorbeam::CampbellDiagram diagram = rotorbeam::campbell_diagram(*system, options);
    benchmark::DoNotOptimize(diagram.crossings.data());
    state.counters["crossings"] = static_cast<double>(diagram.crossings.size());
  }
}

void linearize(benchmark::State& state, bool fd, int size) {
  const auto system = make_system(fd, size);
  rotorbeam::ControlOptions control;
  control.mode = rotorbeam::ControlMode::sdre;
  for (auto _ : state) {
    const rotorbeam::Linearization lin = rotorbeam::linearize(*system, 80.0, &control);
    benchmark::DoNotOptimize(lin.closed_loop.data());
  }
}

BENCHMARK_CAPTURE(rotating_frequencies, fd21, true, 21)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(rotating_frequencies, fd81, true, 81)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(rotating_frequencies, am10, false, 10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(campbell_200, fd21, true, 21)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(campbell_200, fd81, true, 81)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(campbell_200, am10, false, 10)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(linearize, fd21, true, 21)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(linearize, am1, false, 1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
