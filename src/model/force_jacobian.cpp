// HubBeamSystem::force_jacobian: state_jacobian with its pieces kept (include/rotorbeam/model/
// force_jacobian.hpp), for the implicit integrator's structured Newton solver
// (docs/integrators.md).

#include <cmath>

#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

void HubBeamSystem::force_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                                   const Eigen::Ref<const Eigen::VectorXd>& input,
                                   Eigen::Ref<Eigen::MatrixXd> jacobian, ForceJacobian& parts,
                                   DynamicsWorkspace& workspace) const {
  const int n = num_coordinates_;
  parts.resize(n);
  // Columns state_jacobian does not visit (h and θ: no force depends on them) stay zero.
  parts.local.setZero();
  parts.inflow_forces.setZero();
  parts.inflow_rates.setZero();
  keep_jacobian_parts(workspace, &parts);
  try {
    state_jacobian(state, input, jacobian, workspace);
  } catch (...) {
    keep_jacobian_parts(workspace, nullptr);
    throw;
  }
  keep_jacobian_parts(workspace, nullptr);
  // The arrow M(q) (D74), as accelerations() solves it: M_θθ = I_H + N_b (∫ρA (r+x)² +
  // sin²α cᵀ M_cc c − cᵀ K_J c).
  for (int k = 0; k < n; ++k) parts.scratch[k] = state[state_index::beam_coordinate(k)];
  double spin_inertia = parameters_.hub_inertia + blades_ * beam_rotary_inertia_;
  spin_inertia += blades_ * sin_alpha_ * sin_alpha_ *
                  (beam_mass_.array() * parts.scratch.array().square()).sum();
  if (stiffened_) spin_inertia -= blades_ * spin_tension_form(parts.scratch, parts.scratch);
  parts.height_mass = total_mass_;
  parts.angle_inertia = spin_inertia;
  parts.blades = blades_;
  parts.height_coupling = height_border_;
  parts.angle_coupling = angle_border_;
  parts.beam_mass = beam_mass_;
}

}  // namespace rotorbeam
