// Cost of one evaluation of the model through the Dynamics interface (docs/model.md (D42)):
//   derivative      x → ẋ = f(x, u)            (the integrator's inner call)
//   state_jacobian  ∂f/∂x, dense               (the SDRE controller, every control update)
//   input_matrix    ∂f/∂u = [0; M⁻¹ B_q]       (the SDRE controller)
//   rk4_step        one RungeKutta4 step, open loop at the trim torque
//   derivative_stiffened  x → ẋ with centrifugal stiffening (§11), to compare with derivative
//                         in the same run (the bound: at most 25 % more)
//   derivative_table      x → ẋ, stiffened, for a tapered table of properties with 1 %
//                         structural damping ((D81)–(D89)), against derivative_stiffened;
//                         derivative_table_undamped the same table without damping
// for finite differences (§7), N = 21 … 321 nodes, and assumed modes (§8), n = 1 … 20,
// on one realistic state: spinning at 80 rad/s, deflected, vibrating, climbing,
// α = 5°, air on. scripts/bench.sh runs this and prints the table of docs/performance.md.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"
#include "rotorbeam/model/parameters.hpp"
#include "rotorbeam/model/section_properties.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace {

using rotorbeam::Dynamics;
using rotorbeam::HubBeamSystem;

constexpr double kSpinRate = 80.0;  ///< θ̇ of the benchmark state [rad/s]

const std::vector<int> kFiniteDifferenceNodes = {21, 41, 81, 161, 321};
const std::vector<int> kAssumedModes = {1, 2, 5, 10, 20};

rotorbeam::Parameters benchmark_parameters() {
  rotorbeam::Parameters parameters;  // paper Table 1: α = 5°, ρ_f = 1.184 kg/m³ (air on)
  parameters.angle_of_attack = 5.0 * std::numbers::pi / 180.0;
  return parameters;
}

/// The strip tapered to half its mass and 40 % of its stiffness at the tip, 11 stations
/// (examples/blades/tapered_strip.csv).
std::shared_ptr<const rotorbeam::SectionProperties> tapered_table(const rotorbeam::Parameters& p) {
  auto table = std::make_shared<rotorbeam::SectionProperties>();
  for (int i = 0; i <= 10; ++i) {
    const double xi = 0.1 * i;
    table->span_fraction.push_back(xi);
    table->mass_per_length.push_back(p.mass_per_length() * (1.0 - 0.5 * xi));
    table->flatwise_stiffness.push_back(p.bending_stiffness() * (1.0 - 0.6 * xi));
    table->edgewise_stiffness.push_back(100.0 * p.bending_stiffness() * (1.0 - 0.6 * xi));
    table->chord.push_back(p.chord);
    table->twist.push_back(0.0);
  }
  table->span_fraction.back() = 1.0;
  return table;
}

std::unique_ptr<HubBeamSystem> make_system(rotorbeam::DiscretizationMethod method, int size,
                                           bool stiffening = false, bool table = false,
                                           double damping_ratio = 0.01) {
  rotorbeam::Parameters parameters = benchmark_parameters();
  parameters.centrifugal_stiffening = stiffening;
  if (table) {
    parameters.sections = tapered_table(parameters);
    parameters.damping_ratio = damping_ratio;
  }
  rotorbeam::DiscretizationOptions options;
  options.aerodynamics = rotorbeam::AerodynamicsKind::flat_plate;  // the paper's (D15)
  options.method = method;
  if (method == rotorbeam::DiscretizationMethod::finite_difference) {
    options.nodes = size;
  } else {
    options.modes = size;
  }
  return rotorbeam::make_discretization(parameters, options);
}

/// The benchmark state: the paper's static-load deflection (tip −0.0630 cos α,
/// default_tip_deflection) plus a second-mode-like wiggle, a vibrating velocity field, climbing at
/// 0.2 m/s, at 80 rad/s.
Eigen::VectorXd benchmark_state(const Dynamics& dynamics) {
  const rotorbeam::Parameters& p = dynamics.parameters();
  const double length = p.length;
  const double tip = rotorbeam::default_tip_deflection(p.angle_of_attack);
  const Eigen::VectorXd coordinates = dynamics.coordinates_from_shape([&](double x) {
    return tip * rotorbeam::uniform_load_shape(x, length) +
           0.004 * std::sin(2.0 * std::numbers::pi * x / length) * x / length;
  });
  const Eigen::VectorXd velocities = dynamics.coordinates_from_shape([&](double x) {
    return 0.8 * rotorbeam::uniform_load_shape(x, length) -
           0.5 * std::sin(3.0 * std::numbers::pi * x / length) * x / length;
  });
  Eigen::VectorXd state(dynamics.num_states());
  state[rotorbeam::state_index::kHeight] = 0.5;
  state[rotorbeam::state_index::kClimbRate] = 0.2;
  state[rotorbeam::state_index::kAngle] = 1.0;
  state[rotorbeam::state_index::kAngularVelocity] = kSpinRate;
  for (int k = 0; k < dynamics.num_beam_coordinates(); ++k) {
    state[rotorbeam::state_index::beam_coordinate(k)] = coordinates[k];
    state[rotorbeam::state_index::beam_velocity(k)] = velocities[k];
  }
  return state;
}

/// u = [F, T] = [0, T*]: the drag torque that holds 80 rad/s (docs/model.md (D28)).
Eigen::VectorXd trim_input(const Dynamics& dynamics) {
  rotorbeam::TrimState trim;
  dynamics.trim(kSpinRate, 0.0, false, trim, *dynamics.make_workspace());
  Eigen::VectorXd input(rotorbeam::input_index::kCount);
  input << 0.0, trim.torque;
  return input;
}

/// Counters common to every benchmark: problem size and time per beam coordinate.
void set_size_counters(benchmark::State& state, const Dynamics& dynamics) {
  state.counters["states"] = dynamics.num_states();
  state.counters["coordinates"] = dynamics.num_beam_coordinates();
  // Seconds per (call × coordinate): flat if the cost is linear in the size.
  state.counters["time_per_coordinate"] = benchmark::Counter(
      dynamics.num_beam_coordinates(),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void derivative_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method, int size,
                          bool stiffening, bool table = false, double damping_ratio = 0.01) {
  const std::unique_ptr<HubBeamSystem> system =
      make_system(method, size, stiffening, table, damping_ratio);
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd x = benchmark_state(dynamics);
  const Eigen::VectorXd u = trim_input(dynamics);
  Eigen::VectorXd x_dot(dynamics.num_states());
  const std::unique_ptr<rotorbeam::DynamicsWorkspace> workspace = dynamics.make_workspace();
  for (auto _ : state) {
    dynamics.derivative(x, u, x_dot, *workspace);
    benchmark::DoNotOptimize(x_dot.data());
    benchmark::ClobberMemory();
  }
  if (!x_dot.allFinite()) state.SkipWithError("non-finite state derivative");
  set_size_counters(state, dynamics);
}

void unstiffened_derivative_benchmark(benchmark::State& state,
                                      rotorbeam::DiscretizationMethod method, int size) {
  derivative_benchmark(state, method, size, false);
}

void stiffened_derivative_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method,
                                    int size) {
  derivative_benchmark(state, method, size, true);
}

void table_derivative_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method,
                                int size) {
  derivative_benchmark(state, method, size, true, true);
}

void undamped_table_derivative_benchmark(benchmark::State& state,
                                         rotorbeam::DiscretizationMethod method, int size) {
  derivative_benchmark(state, method, size, true, true, 0.0);
}

void state_jacobian_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method,
                              int size) {
  const std::unique_ptr<HubBeamSystem> system = make_system(method, size);
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd x = benchmark_state(dynamics);
  const Eigen::VectorXd u = trim_input(dynamics);
  Eigen::MatrixXd jacobian(dynamics.num_states(), dynamics.num_states());
  const std::unique_ptr<rotorbeam::DynamicsWorkspace> workspace = dynamics.make_workspace();
  for (auto _ : state) {
    dynamics.state_jacobian(x, u, jacobian, *workspace);
    benchmark::DoNotOptimize(jacobian.data());
    benchmark::ClobberMemory();
  }
  if (!jacobian.allFinite()) state.SkipWithError("non-finite state Jacobian");
  set_size_counters(state, dynamics);
  state.counters["jacobian_entries"] = static_cast<double>(jacobian.size());
}

void input_matrix_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method,
                            int size) {
  const std::unique_ptr<HubBeamSystem> system = make_system(method, size);
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd x = benchmark_state(dynamics);
  Eigen::MatrixXd input_matrix(dynamics.num_states(), rotorbeam::input_index::kCount);
  const std::unique_ptr<rotorbeam::DynamicsWorkspace> workspace = dynamics.make_workspace();
  for (auto _ : state) {
    dynamics.input_matrix(x, input_matrix, *workspace);
    benchmark::DoNotOptimize(input_matrix.data());
    benchmark::ClobberMemory();
  }
  if (!input_matrix.allFinite()) state.SkipWithError("non-finite input matrix");
  set_size_counters(state, dynamics);
}

void rk4_step_benchmark(benchmark::State& state, rotorbeam::DiscretizationMethod method, int size) {
  const std::unique_ptr<HubBeamSystem> system = make_system(method, size);
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd initial = benchmark_state(dynamics);
  const Eigen::VectorXd u = trim_input(dynamics);
  rotorbeam::RungeKutta4 integrator(dynamics);
  // The run's default step: min(½ · RK4 stability bound, 1 ms) (simulation.hpp).
  const double step =
      rotorbeam::resolve_timing(dynamics, integrator, rotorbeam::TimeOptions{}).step;
  Eigen::VectorXd x = initial;
  constexpr int kStepsPerRestart = 1000;  // stay near the benchmark state
  int steps = 0;
  bool finite = true;
  for (auto _ : state) {
    integrator.step(u, step, x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    if (++steps == kStepsPerRestart) {
      finite = finite && x.allFinite();
      x = initial;
      steps = 0;
    }
  }
  if (!finite || !x.allFinite()) state.SkipWithError("RK4 step produced a non-finite state");
  set_size_counters(state, dynamics);
  state.counters["step_us"] = step * 1e6;
  state.counters["derivative_calls"] = 4;
}

std::string size_label(rotorbeam::DiscretizationMethod method, int size) {
  return method == rotorbeam::DiscretizationMethod::finite_difference
             ? "fd/N:" + std::to_string(size)
             : "am/n:" + std::to_string(size);
}

void register_family(const std::string& name,
                     void (*function)(benchmark::State&, rotorbeam::DiscretizationMethod, int),
                     rotorbeam::DiscretizationMethod method, const std::vector<int>& sizes) {
  for (int size : sizes) {
    benchmark::RegisterBenchmark((name + "/" + size_label(method, size)).c_str(), function, method,
                                 size)
        ->Unit(benchmark::kNanosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                           std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                           std::to_string(EIGEN_MINOR_VERSION));
  benchmark::AddCustomContext("eigen_simd", Eigen::SimdInstructionSetsInUse());
  benchmark::AddCustomContext("benchmark_state",
                              "theta_dot = 80 rad/s, alpha = 5 deg, air on, deflected + vibrating, "
                              "u = [0, T*(80 rad/s)]");
  for (const auto& [method, sizes] :
       {std::pair{rotorbeam::DiscretizationMethod::finite_difference, kFiniteDifferenceNodes},
        std::pair{rotorbeam::DiscretizationMethod::assumed_modes, kAssumedModes}}) {
    register_family("derivative", unstiffened_derivative_benchmark, method, sizes);
    register_family("derivative_stiffened", stiffened_derivative_benchmark, method, sizes);
    register_family("state_jacobian", state_jacobian_benchmark, method, sizes);
    register_family("input_matrix", input_matrix_benchmark, method, sizes);
  }
  register_family("derivative_table", table_derivative_benchmark,
                  rotorbeam::DiscretizationMethod::finite_difference, {21, 81});
  register_family("derivative_table", table_derivative_benchmark,
                  rotorbeam::DiscretizationMethod::assumed_modes, {2, 10});
  register_family("derivative_table_undamped", undamped_table_derivative_benchmark,
                  rotorbeam::DiscretizationMethod::finite_difference, {21, 81});
  register_family("derivative_table_undamped", undamped_table_derivative_benchmark,
                  rotorbeam::DiscretizationMethod::assumed_modes, {2, 10});
  register_family("rk4_step", rk4_step_benchmark,
                  rotorbeam::DiscretizationMethod::finite_difference, {21});
  register_family("rk4_step", rk4_step_benchmark, rotorbeam::DiscretizationMethod::assumed_modes,
                  {1});

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
