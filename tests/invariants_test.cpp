// docs/model.md (D29): with no air and no torque, p_θ is constant and p_h changes at −m g, for each
// discretization and mesh (up to the integrator's error). Assumed modes also conserve energy.
// Both with and without centrifugal stiffening (§11: p_θ with the new J(c) of (D57)).

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

struct Drift {
  double angular_momentum = 0.0;   ///< max |p_θ(t) − p_θ(0)| / |p_θ(0)|
  double vertical_momentum = 0.0;  ///< max |p_h(t) − (p_h(0) − m g t)| / max(|p_h|, m g t)
  double energy = 0.0;             ///< max |E(t) − E(0)| / |E(0) − V_g|-scale
};

Drift drift_over_one_second(const HubBeamSystem& system, double step) {
  const Parameters& p = system.parameters();
  Eigen::VectorXd x = testing::excited_state(system);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  RungeKutta4 rk4(system);
  const Eigen::VectorXd p0 = system.generalized_momentum(x);
  const double e0 = system.energy(x);
  const double kinetic_scale = 0.5 * p0[1] * x[state_index::kAngularVelocity];
  Drift drift;
  const int steps = static_cast<int>(std::round(1.0 / step));
  for (int i = 1; i <= steps; ++i) {
    rk4.step(u, step, x);
    const double t = i * step;
    const Eigen::VectorXd momentum = system.generalized_momentum(x);
    drift.angular_momentum =
        std::max(drift.angular_momentum, std::abs(momentum[1] - p0[1]) / std::abs(p0[1]));
    const double expected_h = p0[0] - p.total_mass() * p.gravity * t;
    drift.vertical_momentum =
        std::max(drift.vertical_momentum,
                 std::abs(momentum[0] - expected_h) /
                     std::max(std::abs(expected_h), p.total_mass() * p.gravity * t));
    drift.energy = std::max(drift.energy, std::abs(system.energy(x) - e0) / kinetic_scale);
  }
  return drift;
}

TEST(Invariants, FiniteDifferencesConserveMomentaOnAnyMesh) {
  for (bool stiffening : {false, true}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p.centrifugal_stiffening = stiffening;
    for (int nodes : {6, 21}) {
      const FiniteDifferenceBeam beam(p, testing::flat_plate(p), nodes);
      // The step bound (D44) is the beam's at rest; at the test's 60 rad/s the tension raises
      // the highest FD frequency (by ~25 % at N = 6), and RK4's error on the nonlinear
      // p_θ = J(c) θ̇ − sin α s_cᵀ ċ (the tension term of J is much larger than the sin²α one)
      // is ~1e-6 at half the bound. The invariant is the ODE's: the drift falls at RK4's order
      // (measured ~5 per halving of the step at 1/16 → 1/32 of the bound), and at 1/32 it is
      // within today's tolerance.
      const double factor = stiffening ? 1.0 / 32.0 : 0.5;
      const Drift drift = drift_over_one_second(beam, factor * testing::rk4_max_stable_step(beam));
      if (stiffening) {
        const Drift coarser =
            drift_over_one_second(beam, 2.0 * factor * testing::rk4_max_stable_step(beam));
        EXPECT_GT(coarser.angular_momentum / drift.angular_momentum, 8.0) << "N = " << nodes;
      }
      std::printf(
          "FD N = %d, stiffening %d: drift of p_theta %.2e, of p_h %.2e, of energy %.2e (not "
          "asserted)\n",
          nodes, stiffening, drift.angular_momentum, drift.vertical_momentum, drift.energy);
      EXPECT_LT(drift.angular_momentum, 1e-9) << "N = " << nodes << ", stiffening " << stiffening;
      EXPECT_LT(drift.vertical_momentum, 1e-9) << "N = " << nodes << ", stiffening " << stiffening;
    }
  }
}

TEST(Invariants, AssumedModesConserveMomentaAndEnergy) {
  for (bool stiffening : {false, true}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p.centrifugal_stiffening = stiffening;
    for (int modes : {1, 4}) {
      const AssumedModesBeam beam(p, testing::flat_plate(p), modes);
      const double step = std::min(1e-4, 0.5 * testing::rk4_max_stable_step(beam));
      const Drift drift = drift_over_one_second(beam, step);
      std::printf("AM n = %d, stiffening %d: drift of p_theta %.2e, of p_h %.2e, of energy %.2e\n",
                  modes, stiffening, drift.angular_momentum, drift.vertical_momentum, drift.energy);
      EXPECT_LT(drift.angular_momentum, 1e-9) << modes << " modes, stiffening " << stiffening;
      EXPECT_LT(drift.vertical_momentum, 1e-9) << modes << " modes, stiffening " << stiffening;
      EXPECT_LT(drift.energy, 1e-9) << modes << " modes, stiffening " << stiffening;
    }
  }
}

// Structural damping (docs/model.md (D87)) is internal to the beam: with a tapered table of
// properties and damping, p_θ and p_h still hold, while the energy falls. (FD N = 11: the
// damping's fast real eigenvalues −μω_k² set RK4's step (D87a), 1 % keeps the test short.)
TEST(Invariants, HoldWithStructuralDampingOnATaperedBlade) {
  for (bool fd : {true, false}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p.centrifugal_stiffening = !fd;  // FD: the unstiffened model's step (see above)
    auto table = std::make_shared<SectionProperties>();
    table->span_fraction = {0.0, 0.4, 1.0};
    for (double xi : table->span_fraction) {
      table->mass_per_length.push_back(p.mass_per_length() * (1.0 - 0.5 * xi));
      table->flatwise_stiffness.push_back(p.bending_stiffness() * (1.0 - 0.6 * xi));
      table->edgewise_stiffness.push_back(p.bending_stiffness());
      table->chord.push_back(p.chord);
      table->twist.push_back(0.0);
    }
    p.sections = table;
    p.damping_ratio = fd ? 0.01 : 0.05;
    std::unique_ptr<HubBeamSystem> beam;
    if (fd) {
      beam = std::make_unique<FiniteDifferenceBeam>(p, testing::flat_plate(p), 11);
    } else {
      beam = std::make_unique<AssumedModesBeam>(p, testing::flat_plate(p), 3);
    }
    const double step = std::min(1e-4, 0.5 * testing::rk4_max_stable_step(*beam));
    const Drift drift = drift_over_one_second(*beam, step);
    std::printf("%s, damping %.2f: drift of p_theta %.2e, of p_h %.2e, energy change %.2e\n",
                fd ? "FD N = 11" : "AM n = 3", p.damping_ratio, drift.angular_momentum,
                drift.vertical_momentum, drift.energy);
    EXPECT_LT(drift.angular_momentum, 1e-9);
    EXPECT_LT(drift.vertical_momentum, 1e-9);
    EXPECT_GT(drift.energy, 1e-6);  // the damping does remove energy
  }
}

// The invariants are a real check: with air, the drag torque removes angular momentum.
TEST(Invariants, DragRemovesAngularMomentum) {
  const Parameters p = testing::paper_parameters();
  const AssumedModesBeam beam(p, testing::flat_plate(p), 2);
  const Drift drift = drift_over_one_second(beam, 1e-4);
  EXPECT_GT(drift.angular_momentum, 1e-4);
}

}  // namespace
}  // namespace rotorbeam
