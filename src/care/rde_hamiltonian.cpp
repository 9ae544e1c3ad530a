// The Riccati differential equation by Hamiltonian steps (rde_hamiltonian.hpp).

#include "rde_hamiltonian.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unsupported/Eigen/MatrixFunctions>

#include "format.hpp"

namespace rotorbeam::care {

namespace {

/// sign(det) > 0 from the factors: the permutation's sign times the signs of U's diagonal.
bool positive_determinant(const Eigen::PartialPivLU<MatrixXd>& lu) {
  bool positive = lu.permutationP().determinant() > 0;
  for (Index i = 0; i < lu.matrixLU().rows(); ++i) {
    if (lu.matrixLU()(i, i) < 0) positive = !positive;
  }
  return positive;
}

}  // namespace

bool hamiltonian_steps_solution(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                                const MatrixXd& Qf, const std::vector<double>& backward_times,
                                double max_growth, std::vector<MatrixXd>& X, int& steps,
                                std::string& why) {
  const Index n = A.rows();
  // With X = V U⁻¹, d/dτ [U; V] = H [U; V] is the equation in backward time τ = t_f − t.
  MatrixXd H(2 * n, 2 * n);
  H << -A, G, Q, A.transpose();
  // The eigenvalues of H come in pairs λ, −λ̄: the largest |Re λ| is the fastest growth (and
  // decay) of the flow, and ρ h ≤ max_growth keeps Φ₁₁ + Φ₁₂ X well conditioned. When Q is
  // indefinite X may escape to infinity; an escape inside a step turns the sign of
  // det(Φ₁₁ + Φ₁₂ X) (the U block's determinant, positive while X exists), which the step
  // checks, and ρ is then the largest |λ| so that a step turns the flow by at most
  // max_growth radians (two escapes within one step would cancel in the sign).
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<MatrixXd>(H, false).eigenvalues();
  const bool escape_possible =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues()(0) < 0;
  const double rho =
      escape_possible ? lambda.cwiseAbs().maxCoeff() : lambda.real().cwiseAbs().maxCoeff();
  const double longest = *std::max_element(backward_times.begin(), backward_times.end());
  const double max_step = rho > 0 ? max_growth / rho : std::max(longest, 1.0);
  // Visit the times in increasing τ, each reached exactly by whole steps.
  std::vector<std::size_t> order(backward_times.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return backward_times[a] < backward_times[b];
  });
  X.assign(backward_times.size(), MatrixXd());
  MatrixXd Y = 0.5 * (Qf + Qf.transpose());
  double tau = 0;
  steps = 0;
  for (const std::size_t k : order) {
    const double interval = backward_times[k] - tau;
    if (interval > 0) {
      const double count = std::ceil(interval / max_step);
      if (!(count < 1e8)) {
        why = format("the horizon needs %.3g Hamiltonian steps (ρ = %.3g 1/s)", count, rho);
        return false;
      }
      const int substeps = std::max(1, static_cast<int>(count));
      const MatrixXd Phi = (H * (interval / substeps)).exp();
      for (int s = 0; s < substeps; ++s) {
        const MatrixXd Z = Phi.topLeftCorner(n, n) + Phi.topRightCorner(n, n) * Y;
        const MatrixXd N = Phi.bottomLeftCorner(n, n) + Phi.bottomRightCorner(n, n) * Y;
        // Y Z = N, i.e. Zᵀ Yᵀ = Nᵀ (Y symmetric).
        const Eigen::PartialPivLU<MatrixXd> lu(Z.transpose());
        const double rcond = lu.rcond();
        if (!(rcond > 64 * kEps) || !positive_determinant(lu)) {
          why = format(
              "X(t) escapes to infinity near t_f − %.6g s (Φ₁₁ + Φ₁₂ X singular or its determinant "
              "turned negative, rcond %.3g): "
              "no solution on this horizon",
              tau + (s + 1) * interval / substeps, rcond);
          return false;
        }
        Y = lu.solve(N.transpose());
        symmetrize(Y);
        ++steps;
        if (!Y.allFinite()) {
          why = format("X(t) is not finite at t_f − %.6g s: no solution on this horizon",
                       tau + (s + 1) * interval / substeps);
          return false;
        }
      }
      tau = backward_times[k];
    }
    X[k] = Y;
  }
  return true;
}

}  // namespace rotorbeam::care
