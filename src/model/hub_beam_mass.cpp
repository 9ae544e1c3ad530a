// The hub–beam system's mass matrix M(q) (docs/model.md (D26), (D74)) outside the evaluations
// that need a workspace: the dense matrix and its arrow solve for diagnostics, the momenta and
// the energy, and the driven hub's solve with θ̈ given (D91)–(D92).

#include <Eigen/Dense>

#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

namespace {
using ConstStridedMap = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>>;

ConstStridedMap beam_coordinates_of(const Eigen::Ref<const Eigen::VectorXd>& state, int n) {
  return ConstStridedMap(state.data() + state_index::kFirstBeam, n);
}
ConstStridedMap beam_velocities_of(const Eigen::Ref<const Eigen::VectorXd>& state, int n) {
  return ConstStridedMap(state.data() + state_index::kFirstBeam + 1, n);
}
}  // namespace

// The driven hub (D91)–(D92): θ̈ = a is given and the torque T_d on the θ row is unknown. With
// the beam rows eliminated as in accelerations() (b_c one blade's rows),
//   s₀₀ ḧ = r_h − s₀₁ a,   c̈ = M_cc⁻¹ (b_c − C [ḧ, a]ᵀ),   T_d = s₀₁ ḧ + s₁₁ a − r_θ,
// s = A − N_b Cᵀ M_cc⁻¹ C and r = b_hub − N_b Cᵀ M_cc⁻¹ b_c, where b_θ holds the input's torque:
// T_d is what the drive adds to it. O(n), no allocation.
double HubBeamSystem::driven_accelerations(
    const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates, double tension_inertia,
    const Eigen::Ref<const Eigen::VectorXd>& forces, double angular_acceleration,
    Eigen::Ref<Eigen::VectorXd> result) const {
  const int n = num_coordinates_;
  double spin_inertia = parameters_.hub_inertia + blades_ * beam_rotary_inertia_;
  double reduced_height = forces[0];
  double reduced_angle = forces[1];
  const double hub_sin2 = blades_ * sin_alpha_ * sin_alpha_;
  for (int k = 0; k < n; ++k) {
    spin_inertia += hub_sin2 * beam_mass_[k] * beam_coordinates[k] * beam_coordinates[k];
    const double scaled = forces[2 + k] / beam_mass_[k];
    reduced_height -= hub_height_border_[k] * scaled;
    reduced_angle -= hub_angle_border_[k] * scaled;
  }
  if (stiffened_) spin_inertia -= blades_ * tension_inertia;  // J(c) − cᵀ K_J c (D57), (D60)
  const double s00 = total_mass_ - schur_hh_;
  const double s01 = -schur_ht_;
  const double s11 = spin_inertia - schur_tt_;
  const double height_acceleration = (reduced_height - s01 * angular_acceleration) / s00;
  for (int k = 0; k < n; ++k) {
    result[2 + k] = (forces[2 + k] - height_border_[k] * height_acceleration -
                     angle_border_[k] * angular_acceleration) /
                    beam_mass_[k];
  }
  result[0] = height_acceleration;
  result[1] = angular_acceleration;
  return s01 * height_acceleration + s11 * angular_acceleration - reduced_angle;
}

void HubBeamSystem::solve_mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                                      const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                      Eigen::Ref<Eigen::VectorXd> solution) const {
  // M's beam rows are N_b blades' (D74), accelerations() takes one blade's: a copy (diagnostic).
  Eigen::VectorXd per_blade = rhs;
  per_blade.tail(num_coordinates_) /= blades_;
  accelerations(beam_coordinates, per_blade, solution);
}

Eigen::MatrixXd HubBeamSystem::mass_matrix(
    const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates) const {
  const int n = num_coordinates_;
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n + 2, n + 2);
  // N_b blades deflecting alike (D74): every blade entry N_b times.
  mass(0, 0) = total_mass_;
  mass(1, 1) = parameters_.hub_inertia + blades_ * beam_rotary_inertia_ +
               blades_ * sin_alpha_ * sin_alpha_ *
                   (beam_mass_.array() * beam_coordinates.array().square()).sum();
  if (stiffened_)
    mass(1, 1) -= blades_ * spin_tension_form(beam_coordinates, beam_coordinates);  // (D57)
  mass.block(0, 2, 1, n) = hub_height_border_.transpose();
  mass.block(2, 0, n, 1) = hub_height_border_;
  mass.block(1, 2, 1, n) = hub_angle_border_.transpose();
  mass.block(2, 1, n, 1) = hub_angle_border_;
  mass.block(2, 2, n, n) = (blades_ * beam_mass_).asDiagonal();
  return mass;
}

Eigen::VectorXd HubBeamSystem::generalized_momentum(
    const Eigen::Ref<const Eigen::VectorXd>& state) const {
  const int n = num_coordinates_;
  const Eigen::VectorXd coordinates = beam_coordinates_of(state, n);
  const Eigen::VectorXd velocities = beam_velocities_of(state, n);
  Eigen::VectorXd rates(n + 2);
  rates << state[state_index::kClimbRate], state[state_index::kAngularVelocity], velocities;
  return mass_matrix(coordinates) * rates;
}

double HubBeamSystem::energy(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  const int n = num_coordinates_;
  const Eigen::VectorXd coordinates = beam_coordinates_of(state, n);
  const Eigen::VectorXd velocities = beam_velocities_of(state, n);
  Eigen::VectorXd rates(n + 2);
  rates << state[state_index::kClimbRate], state[state_index::kAngularVelocity], velocities;
  const double kinetic = 0.5 * rates.dot(mass_matrix(coordinates) * rates);
  // N_b blades (D74): kinetic from the N_b-blade M, N_b blades' bending and gravity.
  const double bending = blades_ * 0.5 * coordinates.dot(stiffness_dense_ * coordinates);
  const double gravity =
      parameters_.gravity * (total_mass_ * state[state_index::kHeight] +
                             blades_ * cos_alpha_ * mass_coupling_.dot(coordinates));
  return kinetic + bending + gravity;
}

}  // namespace rotorbeam
