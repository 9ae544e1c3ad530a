#pragma once
// The Newton matrix I − γ ∂f/∂x of the implicit integrator on a hub–beam system, solved in
// O(n b²) instead of the dense LU's O(n³) (docs/integrators.md, "the structured linear solver").
//
// In q = [h, θ, c] and its rates the state Jacobian is J = [[0, I], [M⁻¹Pq, M⁻¹Pv]] (each
// coordinate's position and rate interleaved in the state, docs/model.md (D42)), so
// (I − γJ) x = b reduces to the rate block
//   G x_p = M b_p + γ Pq b_q,   G = M − γ Pv − γ² Pq,   x_q = b_q + γ x_p,
// where M is the arrow mass matrix and Pq, Pv the force Jacobians (include/rotorbeam/model/
// force_jacobian.hpp): banded beam blocks of half-bandwidth b (finite differences: b = 2), the
// hub's two rows and columns, and the disc-wide inflow's rank-one term u wᵀ. G is solved as a
// bordered band matrix: the rank-one term becomes a third border (z = wᵀ x_p), the beam block is
// factored by LAPACK's band LU with partial pivoting (dgbtrf) and the 3 × 3 Schur complement of
// the border by Eigen's LU. Exact up to round-off, for any bandwidth (assumed modes: b = n − 1).

#include <lapacke.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "rotorbeam/model/force_jacobian.hpp"

namespace rotorbeam {

class StructuredNewtonSolver {
 public:
  /// Keeps the pieces of the Jacobian (CVODE reuses one over many steps and values of γ) and
  /// finds the half-bandwidth of its beam blocks (exact zeros outside). Allocates only when
  /// the sizes change.
  void set_jacobian(const ForceJacobian& parts);
  /// Factors I − γJ for the kept Jacobian; false if it is singular.
  bool factor(double gamma);
  /// x = (I − γJ)⁻¹ b in the state's order (x may be b). No allocation.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x);
  /// The beam blocks' half-bandwidth found by the last set_jacobian.
  int bandwidth() const { return bandwidth_; }

 private:
  /// G_ij of the rate block in q order.
  double reduced(int i, int j) const;

  ForceJacobian parts_;
  Eigen::MatrixXd position_, velocity_;              // Pq, Pv: local parts, (n + 2)², q order
  Eigen::VectorXd position_rates_, velocity_rates_;  // the inflow's dv_i/dq, dv_i/dq̇
  int n_ = 0;                                        // beam coordinates
  int bandwidth_ = 0;
  double gamma_ = 0.0;
  std::vector<double> band_;  // the beam block of G, LAPACK band storage
  std::vector<lapack_int> pivots_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> border_columns_;  // E, then G_cc⁻¹ E
  Eigen::Matrix<double, 3, Eigen::Dynamic> border_rows_;     // F
  Eigen::Matrix3d corner_;                                   // H
  Eigen::PartialPivLU<Eigen::Matrix3d> schur_;               // of H − F G_cc⁻¹ E
  Eigen::VectorXd rates_, positions_, rhs_, beam_;           // scratch (q order, n + 2; n)
};

}  // namespace rotorbeam
