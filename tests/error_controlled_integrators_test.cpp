// The error-controlled integrators (time.integrator = "adaptive" | "implicit",
// docs/integrators.md): on a harmonic oscillator with a known solution, the global error falls
// with the tolerance, the stop time is hit exactly, the dense output and the root finding are
// accurate to the tolerance; on the rotor, they agree with RK4 at a small step, keep the
// invariants p_θ, p_h of (D29) with the air off, and locate the deflection-limit stop.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/study/run.hpp"
#include "simulation/error_controlled_integrator.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

/// ẍ = −ω² x with x(0) = 1, ẋ(0) = 0: x = cos ωt; the root x − 1/2 at ωt = π/3.
class Oscillator final : public OdeSystem {
 public:
  static constexpr double kOmega = 7.0;  // [rad/s]
  int size() const override { return 2; }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot << x[1], -kOmega * kOmega * x[0];
  }
  void jacobian(double, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::MatrixXd> j) override {
    j << 0.0, 1.0, -kOmega * kOmega, 0.0;
  }
  int num_roots() const override { return with_root ? 1 : 0; }
  void roots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> g) override {
    g[0] = x[0] - 0.5;
  }
  static Eigen::Vector2d exact(double t) {
    return {std::cos(kOmega * t), -kOmega * std::sin(kOmega * t)};
  }
  bool with_root = false;
};

std::unique_ptr<ErrorControlledIntegrator> make(IntegratorKind kind, OdeSystem& system,
                                                double rtol) {
  TimeOptions options;
  options.integrator = kind;
  options.rtol = rtol;
  options.atol = rtol;  // the solution is O(1) (x) and O(ω) (ẋ)
  return make_error_controlled_integrator(options, system, 0.0, Oscillator::exact(0.0));
}

/// max |x(t) − cos ωt| over the steps to t = 2 s (scaled by ω for ẋ), and whether the last
/// step ended exactly at 2 s.
double error_to_two_seconds(IntegratorKind kind, double rtol, bool* hit_the_end = nullptr) {
  Oscillator system;
  const auto integrator = make(kind, system, rtol);
  double time = 0.0, error = 0.0;
  while (time < 2.0) {
    time = integrator->step(2.0).time;
    const Eigen::Vector2d difference = integrator->state() - Oscillator::exact(time);
    error =
        std::max({error, std::abs(difference[0]), std::abs(difference[1]) / Oscillator::kOmega});
  }
  if (hit_the_end != nullptr) *hit_the_end = time == 2.0;
  return error;
}

class Oscillators : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(Oscillators, GlobalErrorFallsWithTheTolerance) {
  // An error-per-step controller makes the global error proportional to the tolerance
  // (Hairer, Nørsett & Wanner I, §II.4): slope d log(error) / d log(rtol) near 1.
  std::vector<double> errors;
  for (double rtol : {1e-5, 1e-7, 1e-9}) {
    bool hit = false;
    errors.push_back(error_to_two_seconds(GetParam(), rtol, &hit));
    EXPECT_TRUE(hit) << "the last step must end at the stop time exactly";
    // Some 14 periods: the global error is a modest multiple of the local tolerance.
    EXPECT_LT(errors.back(), 1e3 * rtol) << "rtol " << rtol;
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double slope = std::log(errors[k - 1] / errors[k]) / std::log(100.0);
    std::printf("%s: error %.2e -> %.2e, slope %.2f\n", to_string(GetParam()), errors[k - 1],
                errors[k], slope);
    // Dormand–Prince (fixed order 5, local extrapolation) is close to proportional (measured
    // 1.08, 0.77). CVODE's BDF changes its order (1–5) with the tolerance, and is not
    // tolerance-proportional (Shampine, Numerical solution of ODEs, §5): measured 0.56, 0.76,
    // so only "at least 10× smaller per 100× tighter" is asked of it.
    if (GetParam() == IntegratorKind::adaptive) {
      EXPECT_GT(slope, 0.7);
      EXPECT_LT(slope, 1.3);
    } else {
      EXPECT_GT(slope, 0.5);
    }
  }
}

TEST_P(Oscillators, DenseOutputAndRootsToTheTolerance) {
  Oscillator system;
  system.with_root = true;
  const double rtol = 1e-9;
  const auto integrator = make(GetParam(), system, rtol);
  double time = 0.0, worst = 0.0;
  StepOutcome outcome;
  Eigen::VectorXd inside(2);
  while (!(outcome = integrator->step(2.0)).root_found) {
    const double before = time;
    time = outcome.time;
    integrator->interpolate(0.5 * (before + time), inside);
    worst = std::max(worst, std::abs(inside[0] - Oscillator::exact(0.5 * (before + time))[0]));
    ASSERT_LT(time, 2.0) << "no root found";
  }
  EXPECT_LT(worst, 100 * rtol) << "dense output mid-step";
  const double root = std::numbers::pi / 3.0 / Oscillator::kOmega;  // cos ωt = 1/2
  EXPECT_NEAR(outcome.time, root, 100 * rtol);
  EXPECT_NEAR(integrator->state()[0], 0.5, 100 * rtol);
}

TEST_P(Oscillators, CountsStepsAndEvaluations) {
  Oscillator system;
  const auto integrator = make(GetParam(), system, 1e-6);
  while (integrator->step(1.0).time < 1.0) {
  }
  const IntegratorStatistics s = integrator->statistics();
  EXPECT_GT(s.steps, 10);
  EXPECT_GE(s.rhs_evaluations, s.steps);
  if (GetParam() == IntegratorKind::implicit) EXPECT_GT(s.jacobian_evaluations, 0);
  // A restart keeps the counts.
  integrator->restart(1.0, Oscillator::exact(1.0));
  integrator->step(2.0);
  EXPECT_EQ(integrator->statistics().steps, s.steps + 1);
}

TEST_P(Oscillators, UnmeetableToleranceIsARunErrorWithTheTime) {
  Oscillator system;
  TimeOptions options;
  options.integrator = GetParam();
  options.rtol = options.atol = 1e-300;
  const auto integrator =
      make_error_controlled_integrator(options, system, 0.0, Oscillator::exact(0.0));
  try {
    integrator->step(1.0);
    integrator->step(1.0);
    FAIL() << "no error at tolerance 1e-300";
  } catch (const RunError& error) {
    EXPECT_NE(std::string(error.what()).find("t = "), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("time.rtol"), std::string::npos) << error.what();
  }
}

INSTANTIATE_TEST_SUITE_P(AdaptiveAndImplicit, Oscillators,
                         ::testing::Values(IntegratorKind::adaptive, IntegratorKind::implicit),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// ---- The rotor -----------------------------------------------------------------------------

struct Finals final : Recorder {
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>&) override {
    times.push_back(t);
    states.push_back(x);
  }
};

// The paper's flat-plate model (its closed-form checks are on it), FD N = 11 or AM n = 3.
std::unique_ptr<HubBeamSystem> rotor(DiscretizationMethod method, const Parameters& p) {
  DiscretizationOptions options = testing::paper_discretization();
  options.method = method;
  options.nodes = 11;
  options.modes = 3;
  return make_discretization(p, options);
}

SimulationSummary run(const Dynamics& system, const Eigen::VectorXd& x0, TimeOptions time,
                      Controller& controller, Recorder& recorder, double limit = 0.0) {
  SimulationOptions options;
  options.time = time;
  options.deflection_limit = limit;
  return simulate(system, controller, x0, options, recorder);
}

/// Tolerances for a global error below 1e-7: the explicit pair's global error here is ~1e-9 at
/// rtol = 1e-9, BDF's ~1e-7 (measured 1.2e-7 on FD N = 11: its error constants are larger and
/// the order drops to 1 at each restart), so BDF gets a ten times tighter rtol.
TimeOptions tight(IntegratorKind kind, double end) {
  const double rtol = kind == IntegratorKind::implicit ? 1e-10 : 1e-9;
  return {.end = end, .integrator = kind, .rtol = rtol, .atol = 1e-3 * rtol};
}

/// RK4 at a small step (≤ 1/16 of its bound and ≤ 10 µs, a whole fraction of 0.5 ms): its
/// error, falling as Δt⁴, is then well below 1e-7 relative on these runs.
TimeOptions fine_rk4(const Dynamics& system, double end) {
  const double target = std::min(testing::rk4_max_stable_step(system) / 16.0, 1e-5);
  const double step = 5e-4 / std::ceil(5e-4 / target);
  return {.end = end, .step = step};
}

/// The largest relative difference of the hub's h, ḣ, θ, θ̇ (each against max(|b_i|, 1e-3) in
/// its unit), and of the beam's coordinates and velocities (each block in the max norm against
/// the block's max norm: a beam component near zero has no relative error of its own).
double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < state_index::kFirstBeam; ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), 1e-3));
  const Eigen::Index n = (b.size() - state_index::kFirstBeam) / 2;
  for (Eigen::Index offset : {0, 1}) {  // coordinates, velocities (interleaved)
    const auto block = [&](const Eigen::VectorXd& v) {
      return Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>>(
          v.data() + state_index::kFirstBeam + offset, n);
    };
    const double scale = block(b).cwiseAbs().maxCoeff();
    if (scale > 0.0) worst = std::max(worst, (block(a) - block(b)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

class Rotors : public ::testing::TestWithParam<DiscretizationMethod> {};

TEST_P(Rotors, AdaptiveAndImplicitAgreeWithFineRk4OpenLoop) {
  const Parameters p = testing::paper_parameters();  // with air (flat plate), the spin-up torque
  const auto system = rotor(GetParam(), p);
  const Eigen::VectorXd x0 = initial_state(*system, InitialConditions{});
  ConstantInput spin_up(0.0, 0.5);
  Finals reference, rows;
  const double end = 0.05;  // [s]
  run(*system, x0, fine_rk4(*system, end), spin_up, reference);
  for (IntegratorKind kind : {IntegratorKind::adaptive, IntegratorKind::implicit}) {
    Finals rows_of_kind;
    const SimulationSummary summary = run(*system, x0, tight(kind, end), spin_up, rows_of_kind);
    ASSERT_TRUE(summary.ok()) << summary.message;
    ASSERT_EQ(rows_of_kind.times.size(), reference.times.size()) << "rows every 1 ms";
    double worst = 0.0;
    for (std::size_t r = 0; r < reference.times.size(); ++r) {
      EXPECT_NEAR(rows_of_kind.times[r], reference.times[r], 1e-12);
      worst = std::max(worst, relative_difference(rows_of_kind.states[r], reference.states[r]));
    }
    std::printf("%s, %s: largest relative difference from RK4 %.2e over %zu rows, %ld steps\n",
                to_string(GetParam()), to_string(kind), worst, reference.times.size(),
                summary.integrator.steps);
    EXPECT_LT(worst, 1e-7) << to_string(kind);
    EXPECT_EQ(summary.end_time, end);
  }
}

TEST_P(Rotors, MomentaHoldToTheToleranceWithTheAirOff) {
  // docs/model.md (D29): no air and no torque: p_θ constant, p_h(t) = p_h(0) − m g t.
  const Parameters p = testing::without_air(testing::paper_parameters());
  const auto system = rotor(GetParam(), p);
  const Eigen::VectorXd x0 = testing::excited_state(*system);
  const Eigen::VectorXd p0 = system->generalized_momentum(x0);
  ConstantInput none(0.0, 0.0);
  for (IntegratorKind kind : {IntegratorKind::adaptive, IntegratorKind::implicit}) {
    Finals rows;
    run(*system, x0, tight(kind, 0.1), none, rows);
    double angular = 0.0, vertical = 0.0;
    for (std::size_t r = 0; r < rows.times.size(); ++r) {
      const Eigen::VectorXd momentum = system->generalized_momentum(rows.states[r]);
      const double expected_h = p0[0] - system->total_mass() * p.gravity * rows.times[r];
      angular = std::max(angular, std::abs(momentum[1] - p0[1]) / std::abs(p0[1]));
      vertical = std::max(
          vertical, std::abs(momentum[0] - expected_h) /
                        std::max(std::abs(expected_h), system->total_mass() * p.gravity * 0.1));
    }
    std::printf("%s, %s: drift of p_theta %.2e, of p_h %.2e\n", to_string(GetParam()),
                to_string(kind), angular, vertical);
    EXPECT_LT(angular, 1e-7) << to_string(kind);
    EXPECT_LT(vertical, 1e-7) << to_string(kind);
  }
}

INSTANTIATE_TEST_SUITE_P(BothDiscretizations, Rotors,
                         ::testing::Values(DiscretizationMethod::finite_difference,
                                           DiscretizationMethod::assumed_modes),
                         [](const auto& info) {
                           return info.param == DiscretizationMethod::finite_difference
                                      ? std::string("FD")
                                      : std::string("AM");
                         });

TEST(RotorStops, DeflectionLimitLocatedToTheTolerance) {
  // The CLI test's spin-up (1e6 N·m bends the tip past 0.2 m within milliseconds).
  const Parameters p = testing::paper_parameters();
  const auto system = rotor(DiscretizationMethod::finite_difference, p);
  const Eigen::VectorXd x0 = initial_state(*system, InitialConditions{});
  ConstantInput spin_up(0.0, 1e6);
  const double limit = 0.2;  // [m]
  Finals fine;
  const TimeOptions rk4 = fine_rk4(*system, 0.1);
  const SimulationSummary reference = run(*system, x0, rk4, spin_up, fine, limit);
  ASSERT_EQ(reference.status, SimulationStatus::deflection_limit) << reference.message;
  // RK4 stops at the first step past the limit: the crossing is within its last step.
  const double latest = reference.end_time, earliest = latest - rk4.step;
  for (IntegratorKind kind : {IntegratorKind::adaptive, IntegratorKind::implicit}) {
    Finals rows;
    const SimulationSummary summary = run(*system, x0, tight(kind, 0.1), spin_up, rows, limit);
    ASSERT_EQ(summary.status, SimulationStatus::deflection_limit) << summary.message;
    EXPECT_NEAR(std::abs(system->deflection(summary.final_state, p.length)), limit, 1e-7);
    EXPECT_GE(summary.end_time, earliest - 1e-9);
    EXPECT_LE(summary.end_time, latest + 1e-9);
    EXPECT_EQ(rows.times.back(), summary.end_time) << "the last row is at the stop";
  }
}

TEST(SampledControl, SdreWithRk4AndImplicitAgreeToTheTolerance) {
  // The same SDRE controller at 2 kHz, held between samples: RK4 at a small step that divides
  // the period, and implicit stopping at each sample. The updates see the same states up to
  // the integrators' errors, so the runs agree to them. (The torque itself is not compared
  // relatively: T = −K (x − x_ref) amplifies a relative error of x by |x| / |x − x_ref|.)
  const std::vector<std::string> settings = {"control.mode=sdre",
                                             "beam.alpha_deg=5",
                                             "control.omega_ref=80",
                                             "beam.centrifugal_stiffening=false",
                                             "aerodynamics.model=flat-plate",
                                             "discretization.nodes=11",
                                             "control.rate_hz=2000",
                                             "time.end=0.05"};
  const RunConfig config = parse_run_config("", "test", settings);
  const auto plant = make_discretization(config.parameters, config.discretization);
  const Eigen::VectorXd x0 = initial_state(*plant, config.initial);
  Finals reference, rows;
  const auto rk4_controller = make_controller(config, *plant, {});
  const SimulationSummary by_rk4 =
      run(*plant, x0, fine_rk4(*plant, 0.05), *rk4_controller, reference);
  const auto implicit_controller = make_controller(config, *plant, {});
  const SimulationSummary by_implicit =
      run(*plant, x0, tight(IntegratorKind::implicit, 0.05), *implicit_controller, rows);
  ASSERT_TRUE(by_rk4.ok()) << by_rk4.message;
  ASSERT_TRUE(by_implicit.ok()) << by_implicit.message;
  EXPECT_EQ(by_implicit.controller_updates, 100);
  EXPECT_EQ(by_rk4.controller_updates, 100);
  ASSERT_EQ(rows.times.size(), reference.times.size());
  double worst = 0.0;
  for (std::size_t r = 0; r < rows.times.size(); ++r)
    worst = std::max(worst, relative_difference(rows.states[r], reference.states[r]));
  std::printf("sampled SDRE: rk4 vs implicit, largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(SampledControl, ClosedLoopWithoutARateIsRefused) {
  for (const char* kind : {"adaptive", "implicit"}) {
    try {
      parse_run_config("", "test", {"control.mode=sdre", std::string("time.integrator=") + kind});
      FAIL() << kind;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("control.rate_hz"), std::string::npos);
    }
  }
}

TEST(RotorStops, TimeStepWithAnErrorControlledIntegratorIsRefused) {
  for (IntegratorKind kind : {IntegratorKind::adaptive, IntegratorKind::implicit}) {
    TimeOptions time{.step = 1e-5, .integrator = kind};
    EXPECT_THROW(time.validate(), InputError);
    time.step = 0.0;
    for (double bad : {0.0, -1e-6, 1.0, 2.0, std::nan("")}) {
      time.rtol = bad;
      EXPECT_THROW(time.validate(), InputError) << bad;
      time.rtol = 1e-6;
      time.atol = bad;
      EXPECT_THROW(time.validate(), InputError) << bad;
      time.atol = 1e-9;
    }
    EXPECT_NO_THROW(time.validate());
  }
}

}  // namespace
}  // namespace rotorbeam
