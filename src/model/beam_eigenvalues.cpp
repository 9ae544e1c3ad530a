#include "model/beam_eigenvalues.hpp"

#include <lapacke.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <string>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

Eigen::VectorXcd general_eigenvalues(Eigen::MatrixXd a) {
  const auto n = static_cast<lapack_int>(a.rows());
  if (a.cols() != a.rows()) throw InputError("eigenvalues: the matrix is not square");
  if (n == 0) return {};
  if (!a.allFinite()) throw RunError("eigenvalues: the matrix has a non-finite entry");
  Eigen::VectorXd real(n), imaginary(n);
  const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, a.data(), n, real.data(),
                                        imaginary.data(), nullptr, 1, nullptr, 1);
  if (info != 0) {
    throw RunError("eigenvalues: LAPACK dgeev failed (info = " + std::to_string(info) +
                   (info > 0 ? ", the QR iteration did not converge)" : ")"));
  }
  Eigen::VectorXcd values(n);
  values.real() = real;
  values.imag() = imaginary;
  return values;
}

std::optional<double> lowest_eigenvalue(const Eigen::SparseMatrix<double>& stiffness,
                                        const Eigen::VectorXd& mass) {
  const Eigen::Index n = mass.size();
  if (n == 0 || stiffness.rows() != n || stiffness.cols() != n || !(mass.array() > 0.0).all())
    return std::nullopt;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(stiffness);
  if (lu.info() != Eigen::Success) return std::nullopt;
  // The dominant eigenvalue ν = 1/λ₁ of K⁻¹M, from a start with a share of every mode's
  // shape (all ones: the first mode of a cantilever has one sign). With ‖x‖ = 1 and
  // y = K⁻¹M x, ν ≈ xᵀy, and ‖y − ν x‖ is how far x is from being an eigenvector: a complex
  // or a negative dominant pair keeps it large, however steady ‖y‖ may be.
  // Settled: three steps in a row change ν by less than 1e-9 of itself with x an
  // eigenvector to 1e-6. The solves' round-off leaves ν a noise of about ε cond(K), 1e-10 at
  // N = 1001 (cond ≈ 1e12); converging at the rate r = λ₁/λ₂ (1/39 for the bare cantilever,
  // ≈ 1/6 stiffened), ν is then within 1e-9 r/(1 − r) of its limit.
  constexpr double kSettled = 1e-9, kEigenvector = 1e-6;
  constexpr int kMaxSteps = 500;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n).normalized();
  Eigen::VectorXd y(n);
  double last = 0.0;
  int settled = 0;
  for (int step = 0; step < kMaxSteps; ++step) {
    y = lu.solve(mass.cwiseProduct(x));
    const double nu = x.dot(y);
    const double norm = y.norm();
    if (!(norm > 0.0 && std::isfinite(norm))) return std::nullopt;
    const bool eigenvector = (y - nu * x).norm() <= kEigenvector * norm;
    settled = eigenvector && std::abs(nu - last) <= kSettled * std::abs(nu) ? settled + 1 : 0;
    if (settled == 3) return nu > 0.0 ? std::optional<double>(1.0 / nu) : std::nullopt;
    last = nu;
    x = y / norm;
  }
  return std::nullopt;
}

double lowest_real_eigenvalue(const Eigen::SparseMatrix<double>& stiffness,
                              const Eigen::VectorXd& mass) {
  if (const std::optional<double> lowest = lowest_eigenvalue(stiffness, mass)) return *lowest;
  return general_eigenvalues(mass.cwiseInverse().asDiagonal() * Eigen::MatrixXd(stiffness))
      .real()
      .minCoeff();
}

}  // namespace rotorbeam
