// The closed-loop criterion that the paper's flat plate cannot meet (docs/validation.md, "The
// closed-loop criterion with blade elements"): torque only, α = 5°, ω_d = 80 rad/s, the paper's
// beam, blade elements with uniform or BEMT inflow, FD N = 21 and AM n = 1, 10 s. The speed
// error shrinks over the last half of the run and ends below 0.2 %; the climb rate tends to the
// steady climb rate that the hover analysis (the hub held, docs/model.md §13) predicts at
// ω_d, within 1 %. With the flat plate the rotor climbs faster and faster instead (lift grows
// with the climb rate), and tests/sdre_controller_test.cpp checks that model's own criterion.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rotorbeam/analysis/hover.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/control/sdre_controller.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

constexpr double kReference = 80.0;  // ω_d [rad/s]
constexpr double kEnd = 10.0;        // [s]

// The mean climb rate [m/s] over the samples of `trace` with a ≤ t ≤ b.
double mean_climb_rate(const testing::HubTrace& trace, double a, double b) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (trace.time[i] >= a - 1e-9 && trace.time[i] <= b + 1e-9) {
      sum += trace.climb_rate[i];
      ++count;
    }
  }
  EXPECT_GT(count, 0);
  return sum / count;
}

// The largest relative speed error over a ≤ t ≤ b.
double worst_error(const testing::HubTrace& trace, double a, double b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (trace.time[i] >= a - 1e-9 && trace.time[i] <= b + 1e-9)
      worst = std::max(worst, std::abs(trace.speed[i] - kReference) / kReference);
  }
  return worst;
}

void expect_the_criterion(const std::string& inflow, const std::vector<std::string>& mesh) {
  // The configuration of the docs' commands: examples/finite_difference.toml's paper beam
  // (no stiffening) with blade elements (the default linear polar, one blade).
  std::vector<std::string> settings = {"control.mode=sdre",
                                       "control.inputs=torque",
                                       "control.omega_ref=80",
                                       "beam.alpha_deg=5",
                                       "beam.centrifugal_stiffening=false",
                                       "aerodynamics.model=blade-element",
                                       "aerodynamics.inflow=" + inflow,
                                       "time.output_interval=0.01"};
  settings.insert(settings.end(), mesh.begin(), mesh.end());
  const RunConfig config = parse_run_config("", "test", settings);
  const auto plant = make_discretization(config.parameters, config.discretization);
  const auto controller = make_controller(config, *plant, {});
  SimulationOptions options;
  options.time = config.time;
  options.time.end = kEnd;
  testing::HubTrace trace;
  const SimulationSummary summary =
      simulate(*plant, *controller, initial_state(*plant, config.initial), options, trace);
  ASSERT_TRUE(summary.ok()) << summary.message;

  // The speed error: the worst of each second of the last half shrinks, and the end is below
  // 0.2 %.
  for (double t = 5.0; t < kEnd - 0.5; t += 1.0) {
    EXPECT_LT(worst_error(trace, t + 1.0, t + 2.0), worst_error(trace, t, t + 1.0))
        << inflow << ": the speed error grows after t = " << t << " s";
  }
  EXPECT_LT(worst_error(trace, kEnd - 0.01, kEnd), 0.002) << inflow;

  // The climb rate against the steady one at ω_d. The heave settles like e^{−t/τ} (τ ≈ 1–3 s:
  // the thrust's slope in the climb rate against the rotor's mass), so the limit of three
  // half-second means m₁, m₂, m₃ a second apart is Aitken's m₃ + d₂ρ/(1 − ρ), d = differences,
  // ρ = d₂/d₁ (exact for a single exponential); ρ in (0, 1) says it does converge. The speed's
  // own slow error (its integral pole) is a second exponential that biases the estimate at
  // 10 s: on FD N = 21 with uniform inflow it is 0.34 % off at 10 s, 0.09 % at 14 s
  // (docs/validation.md).
  const double steady = steady_climb_rate(*plant, kReference);
  ASSERT_LT(steady, 0.0) << "80 rad/s is below this rotor's hover speed with blade elements";
  const double m1 = mean_climb_rate(trace, 7.5, 8.0);
  const double m2 = mean_climb_rate(trace, 8.5, 9.0);
  const double m3 = mean_climb_rate(trace, 9.5, 10.0);
  const double d1 = m2 - m1, d2 = m3 - m2;
  const double ratio = d2 / d1;
  ASSERT_GT(ratio, 0.0) << inflow << ": the climb rate does not settle monotonically";
  ASSERT_LT(ratio, 1.0) << inflow << ": the climb rate does not settle";
  const double limit = m3 + d2 * ratio / (1.0 - ratio);
  std::printf(
      "%s: speed error %.4f %% at 10 s; climb rate %.5f m/s at 10 s, tends to %.5f m/s "
      "(ratio %.3f per 1 s); hover analysis %.5f m/s\n",
      inflow.c_str(), 100.0 * worst_error(trace, kEnd - 0.01, kEnd), trace.climb_rate.back(), limit,
      ratio, steady);
  EXPECT_NEAR(limit, steady, 0.01 * std::abs(steady))
      << inflow << ": ḣ → " << limit << " m/s, the hover analysis says " << steady << " m/s";
  // And it approaches from the right side: the distance to the steady rate shrinks.
  EXPECT_LT(std::abs(m3 - steady), std::abs(m1 - steady)) << inflow;
}

const std::vector<std::string> kFiniteDifferences = {"discretization.method=finite-difference",
                                                     "discretization.nodes=21"};
const std::vector<std::string> kOneMode = {"discretization.method=assumed-modes",
                                           "discretization.modes=1"};

// FD N = 21 runs 10 s at its 0.15 ms automatic step: 25–55 s in Release, several minutes under
// the sanitizers (scripts/sanitize.sh sets ROTORBEAM_SANITIZED), where the one-mode runs below
// cover the same code. They are the slow tier (a suite named …Slow, tests/CMakeLists.txt).
bool sanitized() { return std::getenv("ROTORBEAM_SANITIZED") != nullptr; }

TEST(ClosedLoopCriterionSlow, UniformInflowOnFiniteDifferences) {
  if (sanitized()) GTEST_SKIP() << "FD N = 21 for 10 s: Release only";
  expect_the_criterion("uniform", kFiniteDifferences);
}
TEST(ClosedLoopCriterionSlow, BemtInflowOnFiniteDifferences) {
  if (sanitized()) GTEST_SKIP() << "FD N = 21 for 10 s: Release only";
  expect_the_criterion("bem", kFiniteDifferences);
}
TEST(ClosedLoopCriterion, UniformInflowOnOneAssumedMode) {
  expect_the_criterion("uniform", kOneMode);
}
TEST(ClosedLoopCriterion, BemtInflowOnOneAssumedMode) { expect_the_criterion("bem", kOneMode); }

}  // namespace
}  // namespace rotorbeam
