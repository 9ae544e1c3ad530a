// The driven hub (docs/model.md (D90)–(D94)): the spin-up and table profiles against their
// closed forms, the driven Jacobian against central differences, the acceptance check of the
// issue (the drive torque, applied to the free hub, reproduces the driven motion to the
// integrator's error), the drive's work against the change of energy, and the three time
// integrators on one driven run.

#include "rotorbeam/model/prescribed_hub.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/spin_profile.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::flat_plate;
using testing::paper_discretization;

// θ̇ at `time` of the spin-up (D90), written out again here.
double spin_up_speed(double omega, double period, double time) {
  if (time >= period) return omega;
  return omega / period *
         (time -
          period / (2.0 * std::numbers::pi) * std::sin(2.0 * std::numbers::pi * time / period));
}

// ∫₀ᵗ f by composite Simpson on 2000 intervals.
template <typename F>
double simpson(F f, double time) {
  const int intervals = 2000;
  const double h = time / intervals;
  double sum = f(0.0) + f(time);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0;
}

TEST(SpinProfile, SpinUpMatchesItsClosedFormAndIsConsistent) {
  const double omega = 80.0, period = 1.5;
  const SpinProfile profile = SpinProfile::spin_up(omega, period);
  const double step = 1e-5;
  for (double t : {0.0, 0.1, 0.37, 0.75, 1.2, 1.49, 1.5, 2.0, 3.7}) {
    const SpinSample s = profile.at(t);
    EXPECT_NEAR(s.angular_velocity, spin_up_speed(omega, period, t), 1e-12 * omega) << t;
    // θ̈ = dθ̇/dt (central difference of the closed form, O(step²)).
    if (t > step) {
      const double derivative =
          (spin_up_speed(omega, period, t + step) - spin_up_speed(omega, period, t - step)) /
          (2.0 * step);
      EXPECT_NEAR(s.angular_acceleration, derivative, 1e-6 * omega / period) << t;
    }
    // θ − θ(0) = ∫θ̇.
    const double angle = simpson([&](double u) { return spin_up_speed(omega, period, u); }, t);
    EXPECT_NEAR(s.angle, angle, 1e-10 * omega * period) << t;
  }
  // Smooth at both ends: θ̇ = θ̈ = 0 at t = 0, θ̈ = 0 when ω_s is reached.
  EXPECT_EQ(profile.at(0.0).angular_velocity, 0.0);
  EXPECT_EQ(profile.at(0.0).angular_acceleration, 0.0);
  EXPECT_NEAR(profile.at(period * (1 - 1e-9)).angular_acceleration, 0.0, 1e-6);
  EXPECT_NEAR(profile.at(period).angle, 0.5 * omega * period, 1e-12 * omega * period);
  // The peak acceleration 2 ω_s / T_s at T_s / 2.
  EXPECT_NEAR(profile.at(0.5 * period).angular_acceleration, 2.0 * omega / period, 1e-12);
}

TEST(SpinProfile, TableIsAMonotoneC1CubicWithItsIntegral) {
  const std::vector<double> times = {0.0, 0.2, 0.5, 0.6, 1.0, 1.4};
  const std::vector<double> speeds = {0.0, 5.0, 30.0, 31.0, 60.0, 60.0};
  const SpinProfile profile = SpinProfile::table(times, speeds, "test");
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_DOUBLE_EQ(profile.at(times[i]).angular_velocity, speeds[i]) << i;
  }
  const double step = 1e-6;
  double previous = -1.0;
  for (double t = 0.0; t <= 1.6; t += 0.003) {
    const SpinSample s = profile.at(t);
    // Monotone rows give a monotone θ̇, within the rows' range: no overshoot past 60.
    EXPECT_GE(s.angular_velocity, previous - 1e-12) << t;
    EXPECT_LE(s.angular_velocity, 60.0 + 1e-12) << t;
    previous = s.angular_velocity;
    // θ̈ = dθ̇/dt, away from the rows (where θ̈ has a kink, which a central difference
    // straddles).
    const bool near_row = std::any_of(times.begin(), times.end(),
                                      [&](double row) { return std::abs(t - row) < 2.0 * step; });
    if (t > step && !near_row) {
      const double derivative =
          (profile.at(t + step).angular_velocity - profile.at(t - step).angular_velocity) /
          (2.0 * step);
      EXPECT_NEAR(s.angular_acceleration, derivative, 1e-4) << t;
    }
    const double angle = simpson([&](double u) { return profile.at(u).angular_velocity; }, t);
    EXPECT_NEAR(s.angle, angle, 1e-6) << t;
  }
  // C¹: θ̈ is continuous at the rows.
  for (std::size_t i = 1; i + 1 < times.size(); ++i) {
    EXPECT_NEAR(profile.at(times[i] - 1e-9).angular_acceleration,
                profile.at(times[i] + 1e-9).angular_acceleration, 1e-5)
        << i;
  }
  // A linear table is reproduced exactly: θ̇ = 3 + 7t, θ̈ = 7, θ = 3t + 3.5t².
  const SpinProfile line = SpinProfile::table({0.0, 0.3, 1.0, 1.1}, {3.0, 5.1, 10.0, 10.7}, "line");
  for (double t : {0.05, 0.3, 0.77, 1.05}) {
    EXPECT_NEAR(line.at(t).angular_velocity, 3.0 + 7.0 * t, 1e-12) << t;
    EXPECT_NEAR(line.at(t).angular_acceleration, 7.0, 1e-11) << t;
    EXPECT_NEAR(line.at(t).angle, 3.0 * t + 3.5 * t * t, 1e-12) << t;
  }
}

TEST(SpinProfile, RefusesBadProfiles) {
  EXPECT_THROW(SpinProfile::spin_up(80.0, 0.0), InputError);
  EXPECT_THROW(SpinProfile::spin_up(80.0, -1.0), InputError);
  EXPECT_THROW(SpinProfile::spin_up(std::nan(""), 1.0), InputError);
  EXPECT_THROW(SpinProfile::table({0.0}, {1.0}, "t"), InputError);
  EXPECT_THROW(SpinProfile::table({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}, "t"), InputError);
  EXPECT_THROW(SpinProfile::table({0.1, 1.0}, {1.0, 2.0}, "t"), InputError);
  EXPECT_THROW(SpinProfile::table({0.0, 1.0}, {1.0, std::nan("")}, "t"), InputError);
}

// A slender, stiffened FD beam with the flat plate's air, at α = 5°.
struct Rotor {
  Parameters parameters;
  std::unique_ptr<HubBeamSystem> system;
  explicit Rotor(DiscretizationOptions options, bool air = true) {
    if (!air) parameters.air_density = 0.0;
    system = make_discretization(parameters, paper_discretization(options));
  }
};

TEST(PrescribedHub, DrivenJacobianMatchesCentralDifferences) {
  for (DiscretizationMethod method :
       {DiscretizationMethod::finite_difference, DiscretizationMethod::assumed_modes}) {
    DiscretizationOptions options;
    options.method = method;
    options.nodes = 9;
    options.modes = 3;
    const Rotor rotor(options);
    const HubBeamSystem& system = *rotor.system;
    const Eigen::VectorXd x = testing::excited_state(system);
    const Eigen::Vector2d u(3.0, 0.0);
    const double acceleration = 25.0;  // θ̈ [rad/s²]
    const auto workspace = system.make_workspace();
    const int n = system.num_states();
    Eigen::MatrixXd jacobian(n, n);
    system.driven_state_jacobian(x, u, jacobian, *workspace);
    Eigen::VectorXd plus(n), minus(n);
    for (int j = 0; j < n; ++j) {
      const double delta = 1e-6 * std::max(1.0, std::abs(x[j]));
      Eigen::VectorXd xp = x, xm = x;
      xp[j] += delta;
      xm[j] -= delta;
      system.driven_derivative(xp, u, acceleration, plus, *workspace);
      system.driven_derivative(xm, u, acceleration, minus, *workspace);
      const Eigen::VectorXd column = (plus - minus) / (2.0 * delta);
      EXPECT_LT((jacobian.col(j) - column).norm(), 1e-6 * std::max(1.0, column.norm()))
          << to_string(method) << ", column " << j;
    }
    EXPECT_EQ(jacobian.row(state_index::kAngularVelocity).norm(), 0.0);
  }
}

// The driven motion at step `step` to `end`: the state every step and the drive torque there.
struct DrivenRun {
  std::vector<Eigen::VectorXd> states;
  std::vector<double> torques;  // T_d [N·m]
};

DrivenRun drive(const PrescribedHub& driven, const Eigen::VectorXd& start, double step,
                long steps) {
  RungeKutta4 integrator(driven);
  const auto workspace = driven.make_workspace();
  Eigen::VectorXd x = start, derivative(start.size());
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(input_index::kCount);
  DrivenRun run;
  for (long i = 0; i <= steps; ++i) {
    run.states.push_back(x);
    run.torques.push_back(driven.drive_torque(i * step, x, u, derivative, *workspace));
    if (i < steps) integrator.step(i * step, u, step, x);
  }
  return run;
}

// The acceptance check: the drive torque T_d(t) of a prescribed spin-up, applied as the
// input torque of the same system with a free hub, reproduces θ̇(t) and the tip deflection.
// The torque is known at the driven run's steps, so the free hub's RK4 takes steps of twice
// that: its stages fall on the table, and what differs is the two runs' RK4 error, which must
// fall as the step's fourth power.
TEST(PrescribedHub, DriveTorqueOnTheFreeHubReproducesTheMotion) {
  DiscretizationOptions options;
  options.nodes = 11;
  const Rotor rotor(options);
  const HubBeamSystem& system = *rotor.system;
  const double omega = 40.0, period = 0.2, end = 0.25;
  const PrescribedHub driven(system, SpinProfile::spin_up(omega, period));
  const Eigen::VectorXd start = initial_state(system, InitialConditions{});
  const double bound = RungeKutta4(system).max_stable_step();
  const double length = rotor.parameters.length;
  std::vector<double> speed_error, tip_error;
  double peak_torque = 0.0;
  for (double fraction : {0.1, 0.05, 0.025}) {
    const long free_steps = static_cast<long>(std::ceil(end / (2.0 * fraction * bound)));
    const double free_step = end / free_steps;
    const DrivenRun run = drive(driven, start, 0.5 * free_step, 2 * free_steps);
    // The free hub, T(t) from the table: RK4 with stages at t, t + h/2, t + h.
    const auto workspace = system.make_workspace();
    Eigen::VectorXd x = start, k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
    const auto input = [&](long row) { return Eigen::Vector2d(0.0, run.torques[row]); };
    double worst_speed = 0.0, worst_tip = 0.0;
    for (long i = 0; i < free_steps; ++i) {
      system.derivative(x, input(2 * i), k1, *workspace);
      system.derivative(x + 0.5 * free_step * k1, input(2 * i + 1), k2, *workspace);
      system.derivative(x + 0.5 * free_step * k2, input(2 * i + 1), k3, *workspace);
      system.derivative(x + free_step * k3, input(2 * i + 2), k4, *workspace);
      x += free_step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      const Eigen::VectorXd& reference = run.states[2 * i + 2];
      worst_speed = std::max(worst_speed, std::abs(x[state_index::kAngularVelocity] -
                                                   reference[state_index::kAngularVelocity]));
      worst_tip = std::max(
          worst_tip, std::abs(system.deflection(x, length) - system.deflection(reference, length)));
    }
    for (double t : run.torques) peak_torque = std::max(peak_torque, std::abs(t));
    // The driven θ̇ is the profile's (RK4 integrates θ̈(t) as Simpson's rule).
    EXPECT_NEAR(run.states.back()[state_index::kAngularVelocity], omega, 1e-9 * omega);
    speed_error.push_back(worst_speed);
    tip_error.push_back(worst_tip);
    std::printf("free step %.3g s: max |Δθ̇| = %.3g rad/s, max |Δv(L)| = %.3g m\n", free_step,
                worst_speed, worst_tip);
  }
  std::printf("peak |T_d| = %.4g N·m\n", peak_torque);
  EXPECT_GT(peak_torque, 0.1);  // a real torque: J θ̈ alone is ~0.1 N·m here
  // Measured: 3.7e-6, 2.3e-7 rad/s and 4.3e-8, 2.7e-9 m at the last two steps (ratios 15.9).
  EXPECT_LT(speed_error[2], 1e-8 * omega);
  EXPECT_LT(tip_error[2], 1e-8);
  // Fourth order: halving the step divides the difference by ~16 (at steps of 0.1 and 0.05 of
  // the stability bound the beam's fastest modes are not yet in RK4's asymptotic range).
  EXPECT_GT(speed_error[1] / speed_error[2], 12.0);
  EXPECT_GT(tip_error[1] / tip_error[2], 12.0);
}

// dE/dt = T_d θ̇ with the air off and no hub force (D94): the drive's work ∫T_d θ̇ dt is the
// change of the energy (kinetic, bending, gravity, the tension's through J(c)). Assumed modes,
// whose stiffened equations conserve energy exactly (invariants_test.cpp).
TEST(PrescribedHub, DriveWorkIsTheChangeOfEnergy) {
  for (bool stiffening : {true, false}) {
    DiscretizationOptions options;
    options.method = DiscretizationMethod::assumed_modes;
    options.modes = 3;
    Parameters p;
    p.air_density = 0.0;
    p.centrifugal_stiffening = stiffening;
    const auto system = make_discretization(p, paper_discretization(options));
    const PrescribedHub driven(*system, SpinProfile::spin_up(60.0, 0.3));
    const Eigen::VectorXd start = initial_state(*system, InitialConditions{});
    const long steps = 4000;  // even, for Simpson's rule
    const double step = 0.4 / steps;
    const DrivenRun run = drive(driven, start, step, steps);
    double work = 0.0;
    for (long i = 0; i <= steps; ++i) {
      const double power = run.torques[i] * run.states[i][state_index::kAngularVelocity];
      work += (i == 0 || i == steps ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * power;
    }
    work *= step / 3.0;
    const double change = system->energy(run.states.back()) - system->energy(start);
    std::printf("stiffening %d: ΔE = %.10g J, ∫T_d θ̇ dt = %.10g J\n", stiffening, change, work);
    EXPECT_GT(change, 1.0);
    EXPECT_NEAR(work, change, 1e-7 * change) << "stiffening " << stiffening;
  }
}

// One driven run through simulate() with each integrator: the same end state to their
// tolerances, and θ̇ the profile's.
TEST(PrescribedHub, EveryIntegratorFollowsTheProfile) {
  DiscretizationOptions options;
  options.nodes = 9;
  const Rotor rotor(options);
  const PrescribedHub driven(*rotor.system, SpinProfile::spin_up(50.0, 0.1));
  const Eigen::VectorXd start = driven.with_initial_speed(initial_state(driven, {}));
  const double bound = RungeKutta4(driven).max_stable_step();
  std::vector<Eigen::VectorXd> ends;
  for (IntegratorKind kind : kIntegratorKinds) {
    SimulationOptions options;
    options.time.end = 0.15;
    options.time.integrator = kind;
    if (kind == IntegratorKind::rk4) {
      options.time.step = 0.03 * bound;  // in RK4's asymptotic range (the test above)
    } else {
      options.time.rtol = 1e-9;
      options.time.atol = 1e-12;
    }
    ConstantInput controller(0.0, 0.0);
    NullRecorder recorder;
    const SimulationSummary summary = simulate(driven, controller, start, options, recorder);
    ASSERT_EQ(summary.status, SimulationStatus::ok) << to_string(kind) << summary.message;
    EXPECT_NEAR(summary.final_state[state_index::kAngularVelocity], 50.0, 1e-6) << to_string(kind);
    ends.push_back(summary.final_state);
  }
  const double length = rotor.parameters.length;
  for (std::size_t k = 1; k < ends.size(); ++k) {
    EXPECT_NEAR(rotor.system->deflection(ends[k], length),
                rotor.system->deflection(ends[0], length), 1e-7)
        << to_string(kIntegratorKinds[k]);
    // ḣ ≈ −2.5 m/s: agreed to 2.5e-7 (adaptive) and 1.7e-7 (implicit) at rtol = 1e-9.
    EXPECT_NEAR(ends[k][state_index::kClimbRate], ends[0][state_index::kClimbRate],
                1e-6 * std::abs(ends[0][state_index::kClimbRate]));
  }
}

TEST(PrescribedHub, UntimedEvaluationsAreRefused) {
  DiscretizationOptions options;
  options.nodes = 7;
  const Rotor rotor(options);
  const PrescribedHub driven(*rotor.system, SpinProfile::spin_up(50.0, 0.1));
  const auto workspace = driven.make_workspace();
  const Eigen::VectorXd x = initial_state(driven, {});
  Eigen::VectorXd dx(x.size());
  EXPECT_TRUE(driven.time_dependent());
  EXPECT_THROW(driven.derivative(x, Eigen::Vector2d::Zero(), dx, *workspace), std::logic_error);
  RungeKutta4 integrator(driven);
  Eigen::VectorXd state = x;
  EXPECT_THROW(integrator.step(Eigen::Vector2d::Zero(), 1e-5, state), std::logic_error);
}

}  // namespace
}  // namespace rotorbeam
