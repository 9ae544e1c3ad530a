#pragma once
// Shared helpers for the physics tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"
#include "rotorbeam/model/mode_shapes.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam::testing {

inline std::shared_ptr<const AerodynamicModel> flat_plate(const Parameters& p) {
  return std::make_shared<FlatPlateAerodynamics>(p.air_density, p.chord, p.angle_of_attack);
}

/// The paper's model (preset "paper", beam.centrifugal_stiffening = false): Table 1 without the
/// centrifugal tension. The structs default to the physical rotor, as a configuration does.
inline Parameters paper_parameters() {
  Parameters p;
  p.centrifugal_stiffening = false;
  return p;
}

/// `options` with the paper's flat plate (D15) (preset "paper", aerodynamics.model =
/// "flat-plate"), and the blade-element options and polar the structs once defaulted to
/// (uniform inflow, the flat-plate polar), which the flat plate does not use.
inline DiscretizationOptions paper_discretization(DiscretizationOptions options = {}) {
  options.aerodynamics = AerodynamicsKind::flat_plate;
  options.blade_element = BladeElementOptions{};
  options.polar = nullptr;
  return options;
}

inline Parameters without_air(Parameters p) {
  p.air_density = 0.0;
  return p;
}

/// A state for the invariant tests: climbing at 0.3 m/s, spinning at 60 rad/s, the beam bent to a
/// tip deflection of −0.05 m, and its velocities excited too.
inline Eigen::VectorXd excited_state(const Dynamics& system) {
  Eigen::VectorXd x = initial_state(system, InitialConditions{.height = 0.0,
                                                              .climb_rate = 0.3,
                                                              .angle = 0.2,
                                                              .angular_velocity = 60.0,
                                                              .tip_deflection = -0.05});
  for (int k = 0; k < system.num_beam_coordinates(); ++k)
    x[state_index::beam_velocity(k)] = 0.05 * std::sin(k + 1.0);
  return x;
}

/// Records the hub's speed θ̇ [rad/s] and climb rate ḣ [m/s] at each output time [s].
struct HubTrace final : Recorder {
  std::vector<double> time, speed, climb_rate;
  void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>&) override {
    time.push_back(t);
    speed.push_back(x[state_index::kAngularVelocity]);
    climb_rate.push_back(x[state_index::kClimbRate]);
  }
};

/// (β_i L)² √(EI / (ρA L⁴)), the cantilever's i-th natural frequency [rad/s].
inline double analytic_cantilever_frequency(const Parameters& p, int mode_number) {
  const double beta_l = cantilever_eigenvalue(mode_number);
  return beta_l * beta_l *
         std::sqrt(p.bending_stiffness() / (p.mass_per_length() * std::pow(p.length, 4)));
}

/// The RK4 stability bound of `system` [s]: 2√2 / ω_max (Integrator::max_stable_step).
inline double rk4_max_stable_step(const Dynamics& system) {
  return RungeKutta4(system).max_stable_step();
}

/// Observed order of convergence from errors at two mesh sizes whose ratio is `refinement`.
inline double observed_order(double coarse_error, double fine_error, double refinement = 2.0) {
  return std::log(std::abs(coarse_error) / std::abs(fine_error)) / std::log(refinement);
}

/// The analytic ∂f/∂x against central differences of ẋ = f(x, u) with Richardson
/// extrapolation (error O(h⁴)), so that h can be large enough to keep rounding of the stiff
/// forces out of the comparison.
/// `step` scales the difference step h = step · max(1, |x_j|).
inline void expect_jacobian_matches_differences(const Dynamics& system, const Eigen::VectorXd& x,
                                                const Eigen::VectorXd& u, double step = 1e-2) {
  const int n = system.num_states();
  const std::unique_ptr<DynamicsWorkspace> workspace = system.make_workspace();
  Eigen::MatrixXd analytic(n, n);
  system.state_jacobian(x, u, analytic, *workspace);
  Eigen::VectorXd plus(n), minus(n);
  const auto central = [&](int j, double h) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    system.derivative(xp, u, plus, *workspace);
    system.derivative(xm, u, minus, *workspace);
    return Eigen::VectorXd((plus - minus) / (2 * h));
  };
  for (int j = 0; j < n; ++j) {
    const double h = step * std::max(1.0, std::abs(x[j]));
    const Eigen::VectorXd numeric = (4.0 * central(j, 0.5 * h) - central(j, h)) / 3.0;
    EXPECT_LT((analytic.col(j) - numeric).norm(), 1e-8 * (1.0 + numeric.norm())) << "column " << j;
  }
}

}  // namespace rotorbeam::testing
