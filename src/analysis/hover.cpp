#include "rotorbeam/analysis/hover.hpp"

#include <cmath>
#include <memory>
#include <numbers>

#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/aero/momentum_inflow.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {
// The state of the hub held at the trim: ḣ = V_c, θ̇ = ω, c = c*, ċ = 0.
Eigen::VectorXd trim_state_vector(const HubBeamSystem& system, const TrimState& trim,
                                  double angular_velocity, double climb_speed) {
  Eigen::VectorXd state = Eigen::VectorXd::Zero(system.num_states());
  state[state_index::kClimbRate] = climb_speed;
  state[state_index::kAngularVelocity] = angular_velocity;
  for (Eigen::Index k = 0; k < trim.beam_coordinates.size(); ++k)
    state[state_index::beam_coordinate(static_cast<int>(k))] = trim.beam_coordinates[k];
  return state;
}
}  // namespace

// docs/model.md (D73).
HoverPoint hover_point(const HubBeamSystem& system, double angular_velocity, double climb_speed) {
  const Parameters& p = system.parameters();
  const std::unique_ptr<DynamicsWorkspace> workspace = system.make_workspace();
  TrimState trim;
  system.trim(angular_velocity, climb_speed, true, trim, *workspace);
  HoverPoint point;
  point.pitch = p.angle_of_attack;
  point.angular_velocity = angular_velocity;
  point.climb_speed = climb_speed;
  // F* = m g − T, m = m_H + N_b m_b (D74).
  point.thrust = system.total_mass() * p.gravity - trim.force;
  point.torque = trim.torque;
  point.power = point.torque * angular_velocity;
  const double radius = p.hub_radius + p.length;
  const double area = std::numbers::pi * radius * radius;
  const double tip_speed = angular_velocity * radius;
  if (p.air_density > 0.0 && tip_speed > 0.0) {
    point.thrust_coefficient = point.thrust / (p.air_density * area * tip_speed * tip_speed);
    point.power_coefficient =
        point.power / (p.air_density * area * tip_speed * tip_speed * tip_speed);
    if (point.power > 0.0 && point.thrust > 0.0) {
      const double ideal =
          point.thrust *
          (climb_speed +
           momentum_inflow(point.thrust, climb_speed, p.air_density, area).induced_velocity);
      point.figure_of_merit = ideal / point.power;
    }
  }
  const Eigen::VectorXd state = trim_state_vector(system, trim, angular_velocity, climb_speed);
  point.tip_deflection = system.deflection(state, p.length);

  const Eigen::VectorXd& x = system.load_grid_points();
  const Eigen::Index size = x.size();
  point.stations = x;
  for (auto* v : {&point.induced_velocity, &point.inflow_angle, &point.angle_of_attack,
                  &point.lift_coefficient, &point.thrust_per_length, &point.deflection})
    v->setZero(size);
  const Eigen::VectorXd tangential = (p.hub_radius + x.array()) * angular_velocity;
  const Eigen::VectorXd vertical = Eigen::VectorXd::Constant(size, climb_speed);
  const auto* blade = dynamic_cast<const BladeElementAerodynamics*>(&system.aerodynamics());
  if (blade && blade->has_uniform_inflow()) {
    point.uniform_inflow =
        blade->uniform_inflow(x, system.load_grid_weights(), tangential, vertical, climb_speed, 0.0)
            .induced_velocity;
  }
  for (Eigen::Index g = 0; g < size; ++g) {
    point.deflection[g] = system.deflection(state, x[g]);
    if (blade) {
      const auto s = blade->station(x[g], tangential[g], climb_speed + point.uniform_inflow);
      point.induced_velocity[g] = s.induced_velocity + point.uniform_inflow;
      point.inflow_angle[g] = s.inflow_angle;
      point.angle_of_attack[g] = s.angle_of_attack;
      point.lift_coefficient[g] = s.lift_coefficient;
      point.thrust_per_length[g] = s.loads.lift;
    } else {
      // The paper's flat plate: no inflow, φ = 0, α_e = α, C_L = 2πα (D15)–(D16).
      point.angle_of_attack[g] = p.angle_of_attack;
      point.lift_coefficient[g] = 2.0 * std::numbers::pi * p.angle_of_attack;
      point.thrust_per_length[g] =
          system.aerodynamics().loads(x[g], tangential[g], climb_speed).lift;
    }
  }
  return point;
}

double steady_climb_rate(const HubBeamSystem& system, double angular_velocity) {
  const Parameters& p = system.parameters();
  const std::unique_ptr<DynamicsWorkspace> workspace = system.make_workspace();
  TrimState trim;
  const double weight = system.total_mass() * p.gravity;  // hub and N_b blades (D74)
  // T(V_c) − m g = −F*.
  const auto excess = [&](double climb) {
    system.trim(angular_velocity, climb, true, trim, *workspace);
    return -trim.force;
  };
  const double at_zero = excess(0.0);
  if (at_zero == 0.0) return 0.0;
  const double direction = at_zero > 0.0 ? 1.0 : -1.0;  // thrust falls as V_c grows
  double near = 0.0, near_value = at_zero;
  for (double far = 0.01 * direction; std::abs(far) <= 1000.0; far *= 2.0) {
    const double far_value = excess(far);
    if ((far_value > 0.0) != (near_value > 0.0) || far_value == 0.0) {
      return find_root_brent(excess, near, far, near_value, far_value, 1e-10).root;
    }
    near = far;
    near_value = far_value;
  }
  throw RunError("no steady climb rate within ±1000 m/s at " + std::to_string(angular_velocity) +
                 " rad/s (thrust − weight = " + std::to_string(near_value) + " N there; weight " +
                 std::to_string(weight) + " N)");
}

}  // namespace rotorbeam
