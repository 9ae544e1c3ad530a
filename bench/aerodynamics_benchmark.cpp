// x → ẋ with each air model (docs/performance.md, "Rotor aerodynamics"): the paper's flat plate
// against blade elements with no, uniform (D70) and BEMT (D72) inflow, at FD N = 21 and
// AM n = 1, in one run so that the ratios compare like with like.
//
// The inflow solves start from the previous evaluation's answer (kept in the workspace), so a
// benchmark that evaluates one state over and over would time a perfect warm start. Each model
// instead walks back and forth along a short straight trajectory, x_k = x_0 + k h ẋ(x_0),
// k = 0 … 15, h = 75 µs (half the automatic RK4 step of FD N = 21): consecutive calls differ as
// the stages of a time step do. "cold" benchmarks time the first evaluation (fresh workspace).
// "...-sections" cases give the same blade as a table of 5 stations along the span (chord,
// twist: spanwise_sections.hpp, docs/model.md (D105)–(D107)); "-polars" also a polar per
// station, blended in span (the one-station code).

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>
#include <numbers>

#include "rotorbeam/aero/aerodynamics_factory.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace {

using rotorbeam::DiscretizationMethod;
using rotorbeam::InflowKind;

// 0: flat plate; 1–3: blade element with inflow none, uniform, bem (linear polar defaults);
// 4–6: the same with sections along the span; 7: bem with sections and polars per station.
constexpr int kModels = 8;
// The same blade as a table of 5 stations (the paper's chord, no twist), so that the cases
// compare like with like: what the sections cost, not what another blade costs. With
// `polars`, 5 equal linear polars as separate objects: blended per station.
rotorbeam::SpanwiseSections table_sections(bool polars) {
  rotorbeam::SpanwiseSections s;
  s.span_fraction = {0.0, 0.2, 0.5, 0.8, 1.0};
  s.chord.assign(5, rotorbeam::Parameters{}.chord);  // [m]
  s.twist.assign(5, 0.0);                            // [rad]
  if (polars) {
    for (int k = 0; k < 5; ++k) {
      s.polars.push_back(std::make_shared<rotorbeam::LinearPolar>(5.73, 0.0, 0.01, 0.0, 1.0));
    }
  }
  return s;
}
struct Setup {
  std::unique_ptr<rotorbeam::HubBeamSystem> system;
  Eigen::VectorXd x, u;
};
Setup setup(DiscretizationMethod method, int model) {
  rotorbeam::Parameters p;
  p.centrifugal_stiffening = false;  // the paper's beam (preset "paper")
  rotorbeam::DiscretizationOptions o;
  o.aerodynamics = rotorbeam::AerodynamicsKind::flat_plate;
  o.blade_element = rotorbeam::BladeElementOptions{};
  o.method = method;
  o.nodes = 21;
  o.modes = 1;
  if (model > 0) {
    o.aerodynamics = rotorbeam::AerodynamicsKind::blade_element;
    o.blade_element.inflow = rotorbeam::kInflowKinds[model == 7 ? 2 : (model - 1) % 3];
    if (model >= 4) o.blade_element.sections = table_sections(model == 7);
    o.polar = std::make_shared<rotorbeam::LinearPolar>(5.73, 0.0, 0.01, 0.0, 1.0);
  }
  Setup s{rotorbeam::make_discretization(p, o), {}, Eigen::VectorXd(2)};
  s.x = rotorbeam::initial_state(*s.system, rotorbeam::InitialConditions{});
  s.x[rotorbeam::state_index::kAngularVelocity] = 80.0;
  s.x[rotorbeam::state_index::kClimbRate] = 0.2;
  s.u << 0.0, 0.7;
  return s;
}

void derivative(benchmark::State& state, DiscretizationMethod method, int model) {
  const auto [system, x, u] = setup(method, model);
  Eigen::VectorXd x_dot(system->num_states());
  const auto workspace = system->make_workspace();
  constexpr int kPoints = 16;
  constexpr double kStep = 75e-6;  // [s]
  system->derivative(x, u, x_dot, *workspace);
  Eigen::MatrixXd trajectory(x.size(), kPoints);
  for (int k = 0; k < kPoints; ++k) trajectory.col(k) = x + (k * kStep) * x_dot;
  int k = 0, direction = 1;
  for (auto _ : state) {
    system->derivative(trajectory.col(k), u, x_dot, *workspace);
    benchmark::DoNotOptimize(x_dot.data());
    benchmark::ClobberMemory();
    if (k + direction < 0 || k + direction >= kPoints) direction = -direction;
    k += direction;
  }
}

// The first evaluation in a fresh workspace: the inflow solves start cold (the closed forms).
// The workspace's construction is outside the timing.
void cold_derivative(benchmark::State& state, DiscretizationMethod method, int model) {
  const auto [system, x, u] = setup(method, model);
  Eigen::VectorXd x_dot(system->num_states());
  for (auto _ : state) {
    state.PauseTiming();
    auto workspace = system->make_workspace();
    state.ResumeTiming();
    system->derivative(x, u, x_dot, *workspace);
    benchmark::DoNotOptimize(x_dot.data());
    benchmark::ClobberMemory();
  }
}

void register_all() {
  const char* names[kModels] = {"flat-plate",
                                "blade-element-none",
                                "blade-element-uniform",
                                "blade-element-bem",
                                "blade-element-none-sections",
                                "blade-element-uniform-sections",
                                "blade-element-bem-sections",
                                "blade-element-bem-sections-polars"};
  for (const auto method :
       {DiscretizationMethod::finite_difference, DiscretizationMethod::assumed_modes}) {
    for (int model = 0; model < kModels; ++model) {
      const std::string name =
          std::string("derivative/") +
          (method == DiscretizationMethod::finite_difference ? "fd21/" : "am1/") + names[model];
      benchmark::RegisterBenchmark(
          name.c_str(), [method, model](benchmark::State& s) { derivative(s, method, model); });
    }
    for (int model = 2; model < 4; ++model) {
      const std::string name =
          std::string("cold/") +
          (method == DiscretizationMethod::finite_difference ? "fd21/" : "am1/") + names[model];
      benchmark::RegisterBenchmark(name.c_str(), [method, model](benchmark::State& s) {
        cold_derivative(s, method, model);
      });
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
