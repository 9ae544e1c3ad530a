#pragma once
// The eigenvalues of the beam's M⁻¹K (frequencies at rest and at speed, the step bound, the
// trim's stability check): all of them by LAPACK, or the lowest by inverse iteration.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>

namespace rotorbeam {

/// The eigenvalues of the real n × n matrix `a`, unordered, by LAPACK's dgeev without
/// eigenvectors. LAPACK rather than Eigen's EigenSolver: it is not instrumented by a
/// sanitizer build, where Eigen's took minutes at n = 1000 (in Release the two are alike,
/// ≈ 2 s). RunError if `a` is not finite or the QR iteration does not converge.
Eigen::VectorXcd general_eigenvalues(Eigen::MatrixXd a);

/// The lowest eigenvalue λ₁ [1/s²] of M⁻¹K for a sparse stiffness K [N/m] and a positive
/// diagonal mass M = diag(mass) [kg] whose eigenvalues are real and positive (the beam's, with
/// or without centrifugal stiffening): inverse iteration x ← K⁻¹ M x with one sparse LU,
/// O(n) per step for the banded finite differences. It converges like (λ₁/λ₂)^k; nothing
/// when it has not settled to 1e-9 relative within 500 steps (a close or complex pair, or
/// round-off above that: then ask general_eigenvalues()) or when K is singular.
std::optional<double> lowest_eigenvalue(const Eigen::SparseMatrix<double>& stiffness,
                                        const Eigen::VectorXd& mass);

/// λ₁ [1/s²] of M⁻¹K as lowest_eigenvalue() gives it, or where that has nothing, the smallest
/// real part of general_eigenvalues() of the dense M⁻¹K (RunError as that).
double lowest_real_eigenvalue(const Eigen::SparseMatrix<double>& stiffness,
                              const Eigen::VectorXd& mass);

}  // namespace rotorbeam
