// The linear analyses of docs/model.md §11 against closed forms and against independent
// computations: frequencies at speed, the Campbell crossings and divergence, the
// linearization about trim.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "rotorbeam/analysis/campbell.hpp"
#include "rotorbeam/analysis/linearization.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/errors.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::flat_plate;
using testing::without_air;

std::unique_ptr<HubBeamSystem> make(const Parameters& p, bool finite_differences, int size) {
  if (finite_differences) return std::make_unique<FiniteDifferenceBeam>(p, flat_plate(p), size);
  return std::make_unique<AssumedModesBeam>(p, flat_plate(p), size);
}

struct Case {
  bool finite_differences;
  int size;
};
const Case kCases[] = {{true, 21}, {true, 41}, {false, 1}, {false, 5}};

// With the hub a trillion times heavier than the beam, the free-hub state Jacobian's beam block
// is the held-hub problem: its eigenvalues are ±iω at the speed the state spins at. That is an
// independent path (the analytic Jacobian and the arrow solve) to the frequencies at speed.
TEST(RotatingFrequencies, AgreeWithTheStateJacobianOfAnEffectivelyHeldHub) {
  for (const Case& c : kCases) {
    Parameters p = without_air(testing::paper_parameters());
    p.hub_mass = 1e12;
    p.hub_inertia = 1e12;
    const auto system = make(p, c.finite_differences, c.size);
    RotatingFrequencies solver(*system);
    for (double speed : {0.0, 50.0, 100.0}) {
      const int n = system->num_beam_coordinates();
      Eigen::VectorXd x = Eigen::VectorXd::Zero(system->num_states());
      x[state_index::kAngularVelocity] = speed;
      Eigen::MatrixXd J(system->num_states(), system->num_states());
      system->state_jacobian(x, Eigen::VectorXd::Zero(2), J, *system->make_workspace());
      const Eigen::MatrixXd beam = J.bottomRightCorner(2 * n, 2 * n);
      Eigen::VectorXd from_jacobian = (-beam.eigenvalues().array().square()).real();
      std::sort(from_jacobian.begin(), from_jacobian.end());
      const Eigen::VectorXd& squared = solver.squared_frequencies(speed);
      for (int k = 0; k < std::min(n, 3); ++k) {
        // Each ω² appears twice (±iω): take every other sorted value.
        EXPECT_NEAR(from_jacobian[2 * k], squared[k], 1e-8 * std::abs(squared[k]))
            << (c.finite_differences ? "FD " : "AM ") << c.size << " mode " << k + 1 << " at "
            << speed;
      }
    }
  }
}

TEST(RotatingFrequencies, AtRestAreTheFixedHubFrequencies) {
  for (const Case& c : kCases) {
    const auto system = make(testing::paper_parameters(), c.finite_differences, c.size);
    RotatingFrequencies solver(*system);
    const Eigen::VectorXd at_rest = system->natural_frequencies();
    const Eigen::VectorXd computed = solver.frequencies(0.0);
    for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, computed.size()); ++k) {
      EXPECT_NEAR(computed[k], at_rest[k], 1e-10 * at_rest[k]);
    }
  }
}

// docs/model.md §11: the centrifugal softening is proportional to the mass, so
// ω_k²(Ω, α) − ω_k²(Ω, 0) = −Ω² sin²α for every mode and speed.
TEST(RotatingFrequencies, SofteningIsMinusOmegaSquaredSinSquaredAlpha) {
  for (const Case& c : kCases) {
    Parameters pitched = testing::paper_parameters();
    pitched.angle_of_attack = 5.0 * std::numbers::pi / 180.0;
    Parameters flat = pitched;
    flat.angle_of_attack = 0.0;
    const auto a = make(pitched, c.finite_differences, c.size);
    const auto b = make(flat, c.finite_differences, c.size);
    RotatingFrequencies with_pitch(*a), without_pitch(*b);
    const double s2 = std::pow(std::sin(pitched.angle_of_attack), 2);
    for (double speed = 0.0; speed <= 160.0; speed += 20.0) {
      const Eigen::VectorXd wa = with_pitch.squared_frequencies(speed);
      const Eigen::VectorXd wb = without_pitch.squared_frequencies(speed);
      for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, wa.size()); ++k) {
        EXPECT_NEAR(wa[k] - wb[k], -speed * speed * s2, 1e-9 * std::abs(wb[k])) << "mode " << k + 1;
      }
    }
  }
}

// Without stiffening ω_k² = ω_k0² − Ω² sin²α: mode k diverges at Ω = ω_k0 / sin α, and meets
// the line nΩ at Ω = ω_k0 / √(n² + sin²α). The Campbell root finds must land there.
TEST(Campbell, CrossingsAndDivergenceWithoutStiffeningMatchTheClosedForm) {
  Parameters p = testing::paper_parameters();
  p.angle_of_attack = 5.0 * std::numbers::pi / 180.0;
  p.centrifugal_stiffening = false;
  for (const Case& c : kCases) {
    const auto system = make(p, c.finite_differences, c.size);
    const Eigen::VectorXd omega0 = system->natural_frequencies();
    const double s = std::sin(p.angle_of_attack);
    CampbellOptions options;
    for (int i = 0; i <= 100; ++i) options.speeds.push_back(3.0 * i);  // 0 … 300 rad/s, coarse
    options.num_modes = 1;
    const CampbellDiagram diagram = campbell_diagram(*system, options);
    ASSERT_EQ(diagram.divergences.size(), 1u);
    EXPECT_NEAR(diagram.divergences[0].speed, omega0[0] / s, 1e-9 * omega0[0] / s);
    ASSERT_EQ(diagram.crossings.size(), 6u);
    for (const CampbellCrossing& crossing : diagram.crossings) {
      const double expected = omega0[0] / std::sqrt(crossing.harmonic * crossing.harmonic + s * s);
      EXPECT_NEAR(crossing.speed, expected, 1e-9 * expected) << crossing.harmonic << "P";
      EXPECT_DOUBLE_EQ(crossing.frequency, crossing.harmonic * crossing.speed);
    }
    EXPECT_TRUE(std::isnan(diagram.frequencies(100, 0)));  // 300 rad/s: past the divergence
  }
}

TEST(Campbell, RefusesBadOptions) {
  const auto system = make(testing::paper_parameters(), false, 2);
  const auto expect_input_error = [&](CampbellOptions options) {
    EXPECT_THROW(campbell_diagram(*system, options), InputError);
  };
  expect_input_error({.speeds = {}, .num_modes = 1});
  expect_input_error({.speeds = {-1.0, 2.0}, .num_modes = 1});
  expect_input_error({.speeds = {3.0, 2.0}, .num_modes = 1});
  expect_input_error({.speeds = {0.0, NAN}, .num_modes = 1});
  expect_input_error({.speeds = {0.0, 1.0}, .num_modes = 3});  // the model has 2 modes
}

// A = ∂f/∂x at the trim against central differences of f, to 1e-6 relative (the bar;
// the Richardson-extrapolated check of test_support is tighter).
TEST(Linearization, JacobiansMatchFiniteDifferencesAtTheTrim) {
  for (bool stiffening : {false, true})
    for (const Case& c : kCases) {
      SCOPED_TRACE(std::string("centrifugal stiffening ") + (stiffening ? "on" : "off"));
      Parameters p = testing::paper_parameters();
      p.centrifugal_stiffening = stiffening;
      const auto plant = make(p, c.finite_differences, c.size);
      const Linearization lin = linearize(*plant, 80.0, nullptr);
      // With the tension, f is far from polynomial in c on the default step's scale (1e-2): the
      // difference quotients need 1e-3 (centrifugal_stiffening_test.cpp says why).
      testing::expect_jacobian_matches_differences(*plant, lin.state, lin.input,
                                                   stiffening ? 1e-3 : 1e-2);
      // The trim is an equilibrium: f(x*, u*) = 0 with the hub held.
      const auto workspace = plant->make_workspace();
      Eigen::VectorXd f(plant->num_states());
      plant->derivative(lin.state, lin.input, f, *workspace);
      f[state_index::kAngle] = 0.0;  // θ̇ = Ω: the angle advances, as it should
      EXPECT_LT(f.lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + lin.state.lpNorm<Eigen::Infinity>()));
      // B against differences of f in u (f is affine in u: exact up to rounding).
      for (int j = 0; j < 2; ++j) {
        Eigen::VectorXd up = lin.input, down = lin.input;
        const double h = 1.0;
        up[j] += h;
        down[j] -= h;
        Eigen::VectorXd fp(plant->num_states()), fm(plant->num_states());
        plant->derivative(lin.state, up, fp, *workspace);
        plant->derivative(lin.state, down, fm, *workspace);
        const Eigen::VectorXd numeric = (fp - fm) / (2 * h);
        EXPECT_LT((lin.B.col(j) - numeric).norm(), 1e-6 * numeric.norm());
      }
    }
}

// h and θ are cyclic coordinates: two eigenvalues are zero in the open loop. The paper's flat
// plate adds a third: its lift ∝ U_t² + U_p² has no slope in U_p at hover (U_p = 0), so the
// heave is undamped to first order (h, ḣ a Jordan pair). The SDRE's integral state turns θ's
// zero into a slow real pole, and the closed loop is stable.
TEST(Linearization, OpenLoopHasThreeNeutralModesAndTheClosedLoopIsStable) {
  for (const Case& c : kCases) {
    const auto plant = make(testing::paper_parameters(), c.finite_differences, c.size);
    ControlOptions control;
    control.mode = rotorbeam::ControlMode::sdre;
    const Linearization lin = linearize(*plant, 80.0, &control);
    int neutral = 0;
    for (const LinearMode& m : lin.open_loop) neutral += m.label.starts_with("neutral") ? 1 : 0;
    EXPECT_EQ(neutral, 3);
    ASSERT_FALSE(lin.closed_loop.empty());
    bool slow_real_pole = false;
    for (const LinearMode& m : lin.closed_loop) {
      if (m.label.starts_with("neutral")) continue;  // h: not controlled with torque alone
      EXPECT_LT(m.eigenvalue.real(), 0.0) << m.label;
      if (m.eigenvalue.imag() == 0.0 && m.eigenvalue.real() > -1.0) slow_real_pole = true;
    }
    EXPECT_TRUE(slow_real_pole);
    // Cheap control (b²/r large) sends the finite closed-loop poles of the speed loop to the
    // zero of the weighted output √q_ξ ξ + √q_e ξ̇: s = −√(q_angle / q_speed) = −0.316 1/s.
    // The torque is not free (r = 200) and the beam couples in: within 1 %.
    const double expected = -std::sqrt(control.q_angle / control.q_speed);
    const auto slow = std::min_element(
        lin.closed_loop.begin(), lin.closed_loop.end(), [&](const auto& a, const auto& b) {
          return std::abs(a.eigenvalue - expected) < std::abs(b.eigenvalue - expected);
        });
    EXPECT_NEAR(slow->eigenvalue.real(), expected, 0.01 * std::abs(expected));
    EXPECT_EQ(slow->eigenvalue.imag(), 0.0);
    EXPECT_EQ(slow->label, "spin");
    // The gain acts on z = [ξ, θ̇ − ω_d, c, ċ] only: its h and ḣ columns are zero.
    EXPECT_EQ(lin.gain.col(state_index::kHeight).norm(), 0.0);
    EXPECT_EQ(lin.gain.col(state_index::kClimbRate).norm(), 0.0);
  }
}

TEST(Linearization, RefusesANegativeSpeedAndASpeedWithoutTrim) {
  const auto plant = make(testing::paper_parameters(), false, 1);
  EXPECT_THROW(linearize(*plant, -1.0, nullptr), InputError);
  // Without stiffening the first mode diverges at ω₁₀ / sin α ≈ 236 rad/s: no static trim.
  EXPECT_THROW(linearize(*plant, 300.0, nullptr), RunError);
}

}  // namespace
}  // namespace rotorbeam
