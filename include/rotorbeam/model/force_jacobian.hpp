#pragma once
// ∂f/∂x of a HubBeamSystem in the pieces a structured Newton solver needs (docs/integrators.md,
// "the structured linear solver"). The acceleration rows of ∂f/∂x are M(q)⁻¹ P with
//   P = ∂b/∂x = local + inflow_forces · inflow_ratesᵀ      (b of M q̈ = b; beam rows one blade's)
// where `local` holds the stencils and strip loads (banded beam blocks for finite differences,
// the hub's two rows and columns full) and the rank-one term is the disc-wide inflow's (D71):
// every section sees v_i, which depends on the whole state through the thrust.

#include <Eigen/Core>

namespace rotorbeam {

struct ForceJacobian {
  /// ∂b/∂x without the inflow term, (n + 2) × num_states: rows q = [h, θ, c_1..c_n] (hub rows
  /// [N or N·m per state unit], the beam rows one blade's), columns in the state's order.
  Eigen::MatrixXd local;
  /// ∂b/∂v_i in q order, n + 2 [N·s/m] (zero without a disc-wide inflow).
  Eigen::VectorXd inflow_forces;
  /// dv_i/dx in the state's order, num_states (zero without a disc-wide inflow).
  Eigen::VectorXd inflow_rates;
  // The arrow mass matrix M(q) of (D74), beam rows one blade's:
  //   M = [ m   0      N_b hᵀ ]
  //       [ 0   M_θθ   N_b aᵀ ]
  //       [ h   a      diag(d) ]
  double height_mass = 0.0;         ///< m = m_H + N_b m_b [kg]
  double angle_inertia = 0.0;       ///< M_θθ(c) [kg·m²]
  double blades = 1.0;              ///< N_b
  Eigen::VectorXd height_coupling;  ///< h = cos α m_c [kg]
  Eigen::VectorXd angle_coupling;   ///< a = −sin α s_c [kg·m]
  Eigen::VectorXd beam_mass;        ///< d, the diagonal of M_cc [kg]
  Eigen::VectorXd scratch;          ///< n entries, for the evaluation

  /// Sizes every member for n beam coordinates (allocates only if the size changes).
  void resize(int n) {
    const int states = 4 + 2 * n;
    if (local.rows() != n + 2 || local.cols() != states) local.resize(n + 2, states);
    for (auto* v : {&height_coupling, &angle_coupling, &beam_mass, &scratch}) {
      if (v->size() != n) v->resize(n);
    }
    if (inflow_forces.size() != n + 2) inflow_forces.resize(n + 2);
    if (inflow_rates.size() != states) inflow_rates.resize(states);
  }
};

}  // namespace rotorbeam
