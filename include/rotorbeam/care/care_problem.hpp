#pragma once
// A continuous-time algebraic Riccati problem Aᵀ X + X A − X G X + Q = 0 as data: A, Q and
// either B with R or G, and the exact solution when known (the CAREX collection gives some).
// Reading and writing it as JSON is rotorbeam/io/care_json.hpp.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "rotorbeam/care/riccati.hpp"

namespace rotorbeam {

struct CareProblem {
  std::string id;     ///< "id" (e.g. CAREX "2.2"), empty when absent
  std::string name;   ///< "name", empty when absent
  Eigen::MatrixXd A;  ///< n×n system matrix
  Eigen::MatrixXd B;  ///< n×m input matrix; 0×0 when the problem gives G
  Eigen::MatrixXd R;  ///< m×m input weight; 0×0 when the problem gives G
  Eigen::MatrixXd Q;  ///< n×n state weight
  Eigen::MatrixXd G;  ///< n×n B R⁻¹ Bᵀ when given instead of B, R; 0×0 otherwise
  std::optional<Eigen::MatrixXd> X_exact;  ///< known solution, when the file has one
  /// n×n terminal weight X(t_f) = Q_f of the finite-horizon problem (riccati_differential.hpp),
  /// when the file has one ("Qf"); the algebraic solve ignores it
  std::optional<Eigen::MatrixXd> Qf;

  bool has_input_matrices() const { return B.size() > 0; }  ///< B and R (not G) given
  Eigen::Index num_states() const { return A.rows(); }
  Eigen::Index num_inputs() const { return B.cols(); }  ///< 0 when G is given
};

/// ‖X − X_exact‖_F / ‖X_exact‖_F, or nothing when the problem has no exact solution.
std::optional<double> error_vs_exact(const CareProblem& problem, const Eigen::MatrixXd& X);

/// Solves the problem: Newton–Kleinman from `newton_start` when given, else the direct solve.
CareResult solve_care_problem(const CareProblem& problem, const CareOptions& options = {},
                              const std::optional<Eigen::MatrixXd>& newton_start = {});

}  // namespace rotorbeam
