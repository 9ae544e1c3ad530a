#pragma once
// A continuous-time algebraic Riccati problem Aᵀ X + X A − X G X + Q = 0 as JSON, in the
// format of the CAREX files (tests/data/carex/README.md, after the CAREX collection): an object
// with the keys
//
//     "A": n×n,  "Q": n×n,  and either "B": n×m with "R": m×m, or "G": n×n,
//     "X_exact": n×n or null (optional),  "Qf": n×n or null (optional: the terminal weight of
//     the Riccati differential equation, `rotorbeam care --horizon`; 0 when absent),
//     "id", "name": strings (optional);
//
// matrices are lists of rows of numbers. Other keys are ignored; when B and R are given, G is
// ignored too (the solver forms G = B R⁻¹ Bᵀ itself). Writing uses 17 significant digits, so
// a write followed by a read gives back the same doubles bit for bit. Non-finite entries,
// which JSON cannot hold as numbers, are written as the strings "NaN", "Infinity",
// "-Infinity", and rejected when read.
//
// Errors: anything malformed (not JSON, a missing key, sizes that disagree, a non-finite or
// non-numeric entry) throws rotorbeam::InputError with a one-line reason naming the key.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string_view>

#include "rotorbeam/care/care_problem.hpp"
#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/care/riccati_differential.hpp"

namespace rotorbeam {

/// Reads and validates a problem. `source` names the input in error messages.
CareProblem read_care_problem(const std::filesystem::path& path);
CareProblem read_care_problem(std::istream& in, std::string_view source = "input");
CareProblem parse_care_problem(std::string_view json_text, std::string_view source = "input");

/// A start for Newton–Kleinman: {"X": n×n}. Checked square and finite; the caller checks n.
Eigen::MatrixXd read_care_start(const std::filesystem::path& path);
Eigen::MatrixXd parse_care_start(std::string_view json_text, std::string_view source = "input");

/// Writes {"n", "m", "A", "B", "R", "Q", "G"} with G = B R⁻¹ Bᵀ (for readers that want G);
/// the SDRE controller exports the Riccati problem of a control update with this.
void write_care_problem(std::ostream& out, const MatrixRef& A, const MatrixRef& B,
                        const MatrixRef& R, const MatrixRef& Q);
void write_care_problem(const std::filesystem::path& path, const MatrixRef& A, const MatrixRef& B,
                        const MatrixRef& R, const MatrixRef& Q);
/// Writes a whole problem: B and R, or G; X_exact, id and name when present.
void write_care_problem(std::ostream& out, const CareProblem& problem);
void write_care_problem(const std::filesystem::path& path, const CareProblem& problem);

/// Writes a result as JSON: status, message, warning (null when well conditioned), X, K (when
/// B was given), relative_residual, closed_loop_spectral_abscissa, method, direct_route,
/// iterations, seconds, the condition figures (rcond_R, rcond_U11, hamiltonian_gap,
/// stability_margin, condition_estimate), the certificate and, when given, error_vs_exact.
/// Non-finite figures are written as null.
void write_care_result(std::ostream& out, const CareResult& result,
                       std::optional<double> error_vs_exact = {});
void write_care_result(const std::filesystem::path& path, const CareResult& result,
                       std::optional<double> error_vs_exact = {});

/// Writes a Riccati differential equation result as JSON, in the style of write_care_result:
/// status, message (why the fallback, or null), method, horizon [s], n, X and K at t = 0
/// (when 0 is among the times), the times [s] with X_t (and K_t) as lists of matrices when
/// `whole_trajectory`, closed_form_error_estimate, hamiltonian_steps, seconds, and the
/// algebraic solve of X∞ (care_status, X_infinity, care_relative_residual, distance of X(0)
/// from X∞) when it was tried. Non-finite figures are written as null.
void write_riccati_differential_result(std::ostream& out, const RiccatiDifferentialResult& result,
                                       double horizon, bool whole_trajectory);

}  // namespace rotorbeam
