#include "rotorbeam/simulation/rk4.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "rotorbeam/model/discretization.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

Eigen::VectorXd integrate(const Dynamics& system, const Eigen::VectorXd& x0, double end,
                          int steps) {
  RungeKutta4 rk4(system);
  Eigen::VectorXd x = x0;
  Eigen::VectorXd u(2);
  u << 0.0, 2.0;  // a constant torque spins the hub up
  for (int i = 0; i < steps; ++i) rk4.step(u, end / steps, x);
  return x;
}

// The measured order of accuracy of RK4 on the full nonlinear system (air, torque,
// vibrating beam) is 4: halving the step divides the error by 16.
TEST(RungeKutta4, MeasuredOrderIsFourOnTheHubBeamSystem) {
  const Parameters p = testing::paper_parameters();
  for (const DiscretizationMethod method : kDiscretizationMethods) {
    const auto system = make_discretization(
        p, testing::paper_discretization({.method = method, .nodes = 7, .modes = 3}));
    Eigen::VectorXd x0 = initial_state(*system, InitialConditions{.angular_velocity = 40.0});
    const double end = 0.02;
    const int base =
        static_cast<int>(std::ceil(end / (0.1 * testing::rk4_max_stable_step(*system))));
    const Eigen::VectorXd reference = integrate(*system, x0, end, 64 * base);
    const double e1 = (integrate(*system, x0, end, base) - reference).norm();
    const double e2 = (integrate(*system, x0, end, 2 * base) - reference).norm();
    const double e4 = (integrate(*system, x0, end, 4 * base) - reference).norm();
    EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.25) << to_string(method);
    EXPECT_NEAR(std::log2(e2 / e4), 4.0, 0.25) << to_string(method);
  }
}

/// The test equation on the imaginary axis: an undamped oscillator ḧ = −ω² h in the hub's
/// (h, ḣ); the other states stay put. Only what the integrator calls is implemented.
class Oscillator final : public Dynamics {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  DiscretizationMethod method() const override { unused(); }
  const Parameters& parameters() const override { return parameters_; }
  int num_beam_coordinates() const override { return 0; }
  std::unique_ptr<DynamicsWorkspace> make_workspace() const override {
    return make_empty_workspace();
  }
  void derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> dx,
                  DynamicsWorkspace&) const override {
    dx.setZero();
    dx[state_index::kHeight] = x[state_index::kClimbRate];
    dx[state_index::kClimbRate] = -omega_ * omega_ * x[state_index::kHeight];
  }
  void state_jacobian(const Eigen::Ref<const Eigen::VectorXd>&,
                      const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd>,
                      DynamicsWorkspace&) const override {
    unused();
  }
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd>,
                    DynamicsWorkspace&) const override {
    unused();
  }
  void trim(double, double, bool, TrimState&, DynamicsWorkspace&) const override { unused(); }
  Eigen::VectorXd generalized_momentum(const Eigen::Ref<const Eigen::VectorXd>&) const override {
    unused();
  }
  double energy(const Eigen::Ref<const Eigen::VectorXd>&) const override { unused(); }
  double deflection(const Eigen::Ref<const Eigen::VectorXd>&, double) const override { unused(); }
  double deflection_rate(const Eigen::Ref<const Eigen::VectorXd>&, double) const override {
    unused();
  }
  Eigen::VectorXd coordinates_from_shape(const std::function<double(double)>&) const override {
    unused();
  }
  Eigen::VectorXd integral_weights() const override { unused(); }
  Eigen::VectorXd output_stations() const override { unused(); }
  Eigen::VectorXd natural_frequencies() const override { unused(); }
  double highest_frequency() const override { return omega_; }  ///< ω [rad/s]

 private:
  [[noreturn]] static void unused() {
    throw std::logic_error("not used by the RK4 stability test");
  }
  double omega_;
  Parameters parameters_;
};

/// The RK4 one-step map on the (h, ḣ) plane, measured by stepping each basis vector once.
Eigen::Matrix2d one_step_map(const Oscillator& oscillator, double step) {
  RungeKutta4 rk4(oscillator);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(input_index::kCount);
  Eigen::Matrix2d map;
  for (int j = 0; j < 2; ++j) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(oscillator.num_states());
    x[state_index::kHeight + j] = 1.0;
    rk4.step(u, step, x);
    map.col(j) = x.segment<2>(state_index::kHeight);
  }
  return map;
}

/// max |λ| of a real 2×2 matrix, from its trace and determinant.
double spectral_radius(const Eigen::Matrix2d& M) {
  const double half_trace = 0.5 * M.trace();
  const double determinant = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  const double discriminant = half_trace * half_trace - determinant;
  if (discriminant < 0) return std::sqrt(determinant);  // a complex pair: |λ|² = det
  return std::abs(half_trace) + std::sqrt(discriminant);
}

/// Growth of ω² h² + ḣ² over `steps` steps of `step` from h = 1, ḣ = 0. (In the coordinates
/// (ω h, ḣ) the exact and the RK4 map are rotation-dilations, so this is |R|^(2·steps).)
double growth(const Oscillator& oscillator, double omega, double step, int steps) {
  RungeKutta4 rk4(oscillator);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(input_index::kCount);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(oscillator.num_states());
  x[state_index::kHeight] = 1.0;
  for (int i = 0; i < steps; ++i) rk4.step(u, step, x);
  const double h = x[state_index::kHeight], rate = x[state_index::kClimbRate];
  return (omega * omega * h * h + rate * rate) / (omega * omega);
}

// The stability limit on the imaginary axis, measured: the largest step h for which the RK4
// map of ḧ = −ω² h does not grow (spectral radius ≤ 1), found by bisection to the last bit of
// h. For the classical tableau the stability function R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 gives
// |R(iy)|² = 1 − y⁶/72 + y⁸/576, so the limit is y = hω = 2√2 (Hairer & Wanner, Solving ODEs
// II, §IV.2; docs/model.md D44). Tolerance 1e-13 relative: at the limit
// dρ/d(ln y) = y⁶/72 ≈ 7.1, so a rounding error δρ of the measured radius (a few ulp of the
// O(1)–O(ω) entries of the stepped map and of its determinant, ≲ 1e-14) moves the measured
// limit by δρ/7.1 ≲ 2e-15 relative; 1e-13 leaves a margin of 50 for other roundings (FMA or
// not) and is twelve orders finer than a slip in the tableau would show (a three-stage
// third-order method's limit is √3). Two frequencies check that the limit is one on hω.
TEST(RungeKutta4, StabilityLimitIsTwoRootTwo) {
  const double two_root_two = 2.0 * std::numbers::sqrt2;
  for (const double omega : {1.0, 37.0}) {
    SCOPED_TRACE("omega = " + std::to_string(omega));
    const Oscillator oscillator(omega);
    const auto radius = [&](double step) {
      return spectral_radius(one_step_map(oscillator, step));
    };
    double stable = 1.0 / omega, unstable = 4.0 / omega;  // hω = 1 and hω = 4
    ASSERT_LE(radius(stable), 1.0);
    ASSERT_GT(radius(unstable), 1.0);
    for (int i = 0; i < 200; ++i) {
      const double middle = 0.5 * (stable + unstable);
      if (middle == stable || middle == unstable) break;  // adjacent doubles
      (radius(middle) <= 1.0 ? stable : unstable) = middle;
    }
    const double limit = stable * omega;  // measured hω
    EXPECT_NEAR(limit, two_root_two, 1e-13 * two_root_two);
    EXPECT_NEAR(RungeKutta4(oscillator).imaginary_axis_stability_limit(), limit, 1e-13 * limit);
    // …and the bound it derives from the dynamics' highest frequency is the measured step.
    EXPECT_NEAR(RungeKutta4(oscillator).max_stable_step(), stable, 1e-13 * stable);

    // It is the largest stable step: every smaller step on a grid down to 5 % of it is stable,
    // every larger one up to hω = 4 is not.
    for (int k = 1; k < 100; ++k) {
      const double below = stable * (0.05 + 0.95 * k / 100.0);
      EXPECT_LE(radius(below), 1.0) << "h ω = " << below * omega;
      const double above = stable + (4.0 / omega - stable) * k / 100.0;
      EXPECT_GT(radius(above), 1.0) << "h ω = " << above * omega;
    }

    // Over many steps: 1e-6 below the limit the oscillation decays, 1e-6 above it grows
    // (|R|² − 1 ≈ ∓1.4e-5 per step there, e^(∓0.07) over 5000 steps).
    EXPECT_LT(growth(oscillator, omega, stable * (1 - 1e-6), 5000), 1.0);
    EXPECT_GT(growth(oscillator, omega, stable * (1 + 1e-6), 5000), 1.0);
  }
}

}  // namespace
}  // namespace rotorbeam
