#include "rotorbeam/model/discretization.hpp"

#include <cmath>
#include <stdexcept>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"

namespace rotorbeam {

std::shared_ptr<const Polar> default_polar() {
  using P = DefaultLinearPolar;
  static const std::shared_ptr<const Polar> polar = std::make_shared<LinearPolar>(
      P::lift_slope, P::zero_lift_angle, P::drag0, P::drag1, P::drag2);
  return polar;
}

BladeElementOptions default_blade_element_options() {
  BladeElementOptions options;
  options.inflow = InflowKind::bem;
  return options;
}

void DiscretizationOptions::validate() const {
  if (nodes < FiniteDifferenceBeam::kMinNodes) {
    throw InputError("discretization.nodes = " + std::to_string(nodes) + ": must be at least " +
                     std::to_string(FiniteDifferenceBeam::kMinNodes));
  }
  if (tip_load_points < 0 || tip_load_points > FiniteDifferenceBeam::kMaxTipLoadPoints) {
    throw InputError("discretization.tip_load_points = " + std::to_string(tip_load_points) +
                     ": must be between 0 and " +
                     std::to_string(FiniteDifferenceBeam::kMaxTipLoadPoints));
  }
  if (method == DiscretizationMethod::assumed_modes && tip_load_points != 0) {
    throw InputError("discretization.tip_load_points = " + std::to_string(tip_load_points) +
                     ": applies to finite differences; the assumed modes integrate the air "
                     "loads on their own Gauss grid (leave it at 0)");
  }
  if (modes < 1 || modes > AssumedModesBeam::kMaxModes) {
    throw InputError("discretization.modes = " + std::to_string(modes) +
                     ": must be between 1 and " + std::to_string(AssumedModesBeam::kMaxModes));
  }
}

std::unique_ptr<HubBeamSystem> make_discretization(const Parameters& parameters,
                                                   const DiscretizationOptions& options) {
  options.validate();
  std::shared_ptr<const AerodynamicModel> aerodynamics = make_aerodynamic_model(
      options.aerodynamics, parameters, options.blade_element, options.polar);
  switch (options.method) {
    case DiscretizationMethod::finite_difference:
      return std::make_unique<FiniteDifferenceBeam>(parameters, std::move(aerodynamics),
                                                    options.nodes, options.tip_load_points);
    case DiscretizationMethod::assumed_modes:
      return std::make_unique<AssumedModesBeam>(parameters, std::move(aerodynamics), options.modes,
                                                options.nodes);
  }
  throw std::invalid_argument("make_discretization: not a DiscretizationMethod");
}

double uniform_load_shape(double x, double length) {
  const double l2 = length * length;
  return (x * x * x * x - 4.0 * length * x * x * x + 6.0 * l2 * x * x) / (3.0 * l2 * l2);
}

double default_tip_deflection(double angle_of_attack) {
  return -0.0630 * std::cos(angle_of_attack);
}

double initial_tip_deflection(const InitialConditions& initial, double angle_of_attack) {
  return initial.tip_deflection.value_or(default_tip_deflection(angle_of_attack));
}

Eigen::VectorXd initial_state(const Dynamics& dynamics, const InitialConditions& initial) {
  const Parameters& p = dynamics.parameters();
  const double tip = initial_tip_deflection(initial, p.angle_of_attack);
  const Eigen::VectorXd coordinates = dynamics.coordinates_from_shape(
      [&](double x) { return tip * uniform_load_shape(x, p.length); });
  Eigen::VectorXd state = Eigen::VectorXd::Zero(dynamics.num_states());
  state[state_index::kHeight] = initial.height;
  state[state_index::kClimbRate] = initial.climb_rate;
  state[state_index::kAngle] = initial.angle;
  state[state_index::kAngularVelocity] = initial.angular_velocity;
  for (Eigen::Index k = 0; k < coordinates.size(); ++k) {
    state[state_index::beam_coordinate(static_cast<int>(k))] = coordinates[k];
  }
  return state;
}

double hover_angular_velocity(const Dynamics& dynamics) {
  TrimState trim;
  const std::unique_ptr<DynamicsWorkspace> workspace = dynamics.make_workspace();
  const auto acceleration = [&](double omega) {
    dynamics.trim(omega, 0.0, false, trim, *workspace);
    return trim.hub_acceleration;
  };
  double low = 0.0;
  double high = 10.0;
  while (acceleration(high) < 0.0) {
    low = high;
    high *= 2.0;
    if (high > 1e6) throw RunError("no spin rate below 1e6 rad/s lifts the weight");
  }
  for (int iteration = 0; iteration < 200 && high - low > 1e-13 * high; ++iteration) {
    const double middle = 0.5 * (low + high);
    (acceleration(middle) < 0.0 ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

}  // namespace rotorbeam
