// Riccati problems and results as JSON (format in care_json.hpp).

#include "rotorbeam/io/care_json.hpp"

#include <Eigen/Cholesky>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

using Eigen::Index;
using Eigen::MatrixXd;
using nlohmann::json;

namespace {

std::string quoted(std::string_view text) {
  return json(std::string(text)).dump(-1, ' ', false, json::error_handler_t::replace);
}

// --- Reading -----------------------------------------------------------------------------------

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

std::string lowercase(std::string_view text) {
  std::string result(text);
  for (char& c : result) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return result;
}

constexpr std::string_view kOverflowMark = "overflow:";

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

/// A JSON number token too large for a double (e.g. 1e999).
bool overflows_double(std::string_view token) {
  double value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc::result_out_of_range) return false;
  const std::size_t exponent = token.find_first_of("eE");
  return exponent == std::string_view::npos || token.substr(exponent + 1).find('-') != 0;
}

/// JSON has no NaN or infinity, but some writers (Python's json module) emit the bare words
/// NaN, Infinity, -Infinity, and numbers like 1e999 overflow a double. Turn them into strings
/// so that the matrix reader can say which entry of which key is not finite, instead of a
/// bare syntax error.
std::string quote_non_finite_words(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 16);
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    if ((c >= '0' && c <= '9') ||
        (c == '-' && i + 1 < text.size() && text[i + 1] >= '0' && text[i + 1] <= '9')) {
      std::size_t end = i + 1;
      while (end < text.size() && is_number_char(text[end])) ++end;
      const std::string_view token = text.substr(i, end - i);
      if (overflows_double(token)) {
        out += '"';
        out += kOverflowMark;
        out += token;
        out += '"';
      } else {
        out += token;
      }
      i = end - 1;
      continue;
    }
    const bool signed_word =
        (c == '-' || c == '+') && i + 1 < text.size() && is_letter(text[i + 1]);
    if (is_letter(c) || signed_word) {
      std::size_t end = i + (signed_word ? 1 : 0);
      while (end < text.size() && is_letter(text[end])) ++end;
      const std::string_view word = text.substr(i, end - i);
      const std::string bare = lowercase(signed_word ? word.substr(1) : word);
      if (bare == "nan" || bare == "inf" || bare == "infinity") {
        out += '"';
        out += word;
        out += '"';
        i = end - 1;
        continue;
      }
    }
    out += c;
  }
  return out;
}

json parse_json(std::string_view text, std::string_view source) {
  try {
    return json::parse(quote_non_finite_words(text));
  } catch (const json::exception& error) {
    std::string reason = error.what();
    for (char& c : reason) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    throw InputError(std::string(source) + " is not valid JSON: " + reason);
  }
}

std::string position(Index row, Index col) {
  return "row " + std::to_string(row + 1) + ", column " + std::to_string(col + 1);
}

/// A matrix from a list of rows; `key` names it in errors.
MatrixXd matrix_from_json(const json& value, std::string_view key, std::string_view source) {
  const std::string where = std::string(source) + ": '" + std::string(key) + "'";
  const std::string shape_hint = " must be a list of rows (a list of lists of numbers)";
  if (!value.is_array()) throw InputError(where + shape_hint);
  const Index rows = static_cast<Index>(value.size());
  Index cols = 0;
  for (Index i = 0; i < rows; ++i) {
    const json& row = value[static_cast<std::size_t>(i)];
    if (!row.is_array())
      throw InputError(where + shape_hint + ", but row " + std::to_string(i + 1) +
                       " is not a list");
    if (i == 0) cols = static_cast<Index>(row.size());
    if (static_cast<Index>(row.size()) != cols) {
      throw InputError(where + " has rows of different lengths (row 1 has " + std::to_string(cols) +
                       " entries, row " + std::to_string(i + 1) + " has " +
                       std::to_string(row.size()) + ")");
    }
  }
  MatrixXd M(rows, cols);
  for (Index i = 0; i < rows; ++i) {
    const json& row = value[static_cast<std::size_t>(i)];
    for (Index j = 0; j < cols; ++j) {
      const json& entry = row[static_cast<std::size_t>(j)];
      if (entry.is_number()) {
        M(i, j) = entry.get<double>();
        if (!std::isfinite(M(i, j))) {
          throw InputError(where + " " + position(i, j) +
                           " is not finite (out of the range of double)");
        }
      } else if (entry.is_string() && entry.get<std::string>().starts_with(kOverflowMark)) {
        throw InputError(where + " " + position(i, j) + " is not finite (" +
                         entry.get<std::string>().substr(kOverflowMark.size()) +
                         " overflows a double)");
      } else if (entry.is_string()) {
        const std::string text = lowercase(entry.get<std::string>());
        const bool non_finite = text == "nan" || text == "-nan" || text == "+nan" ||
                                text == "inf" || text == "-inf" || text == "+inf" ||
                                text == "infinity" || text == "-infinity" || text == "+infinity";
        throw InputError(where + " " + position(i, j) + " is " +
                         (non_finite ? "not finite (" + entry.get<std::string>() + ")"
                                     : "not a number (" + entry.dump() + ")"));
      } else {
        throw InputError(where + " " + position(i, j) + " is not a number (" + entry.dump() + ")");
      }
    }
  }
  return M;
}

const json& required(const json& root, std::string_view key, std::string_view source,
                     std::string_view why = {}) {
  const auto it = root.find(std::string(key));
  if (it == root.end() || it->is_null()) {
    throw InputError(std::string(source) + ": key '" + std::string(key) + "' is missing" +
                     std::string(why));
  }
  return *it;
}

std::string dims(const MatrixXd& M) {
  return std::to_string(M.rows()) + "×" + std::to_string(M.cols());
}

void require_shape(const MatrixXd& M, Index rows, Index cols, std::string_view key,
                   std::string_view source, std::string_view rule) {
  if (M.rows() != rows || M.cols() != cols) {
    throw InputError(std::string(source) + ": '" + std::string(key) + "' is " + dims(M) +
                     ", must be " + std::to_string(rows) + "×" + std::to_string(cols) + " " +
                     std::string(rule));
  }
}

std::string optional_text(const json& root, const char* key) {
  const auto it = root.find(key);
  if (it == root.end() || it->is_null()) return {};
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::string read_all(std::istream& in) {
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open '" + path.string() + "' for reading");
  return read_all(in);
}

// --- Writing -----------------------------------------------------------------------------------

/// 17 significant digits (round-trips every double); -0 keeps its sign; NaN and infinities,
/// which JSON numbers cannot hold, become strings (`nan_as_null`: null instead).
void write_number(std::ostream& out, double x, bool nan_as_null = false) {
  if (!std::isfinite(x)) {
    if (nan_as_null) {
      out << "null";
    } else {
      out << (std::isnan(x) ? "\"NaN\"" : (x > 0 ? "\"Infinity\"" : "\"-Infinity\""));
    }
    return;
  }
  if (x == 0 && std::signbit(x)) {
    out << "-0.0";
    return;
  }
  char buffer[40];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general, 17);
  out.write(buffer, end - buffer);
}

void write_matrix(std::ostream& out, std::string_view key, const MatrixRef& M, bool last) {
  out << "  " << quoted(key) << ": [";
  for (Index i = 0; i < M.rows(); ++i) {
    out << (i == 0 ? "\n    [" : ",\n    [");
    for (Index j = 0; j < M.cols(); ++j) {
      if (j > 0) out << ", ";
      write_number(out, M(i, j));
    }
    out << ']';
  }
  out << (M.rows() > 0 ? "\n  ]" : "]") << (last ? "\n" : ",\n");
}

std::ofstream open_for_writing(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError("cannot open '" + path.string() + "' for writing");
  return out;
}

void check_written(std::ostream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw InputError("writing '" + path.string() + "' failed");
}

void check_problem_shapes(const MatrixRef& A, const MatrixRef& B, const MatrixRef& R,
                          const MatrixRef& Q) {
  const Index n = A.rows();
  const Index m = B.cols();
  if (A.cols() != n || B.rows() != n || R.rows() != m || R.cols() != m || Q.rows() != n ||
      Q.cols() != n) {
    throw InputError("write_care_problem: sizes disagree (A " + std::to_string(A.rows()) + "×" +
                     std::to_string(A.cols()) + ", B " + std::to_string(B.rows()) + "×" +
                     std::to_string(B.cols()) + ", R " + std::to_string(R.rows()) + "×" +
                     std::to_string(R.cols()) + ", Q " + std::to_string(Q.rows()) + "×" +
                     std::to_string(Q.cols()) + ")");
  }
}

/// G = B R⁻¹ Bᵀ, when R is positive definite.
std::optional<MatrixXd> formed_g(const MatrixRef& B, const MatrixRef& R) {
  if (!B.allFinite() || !R.allFinite()) return std::nullopt;
  const Eigen::LLT<MatrixXd> cholesky(0.5 * (R + R.transpose()));
  if (cholesky.info() != Eigen::Success) return std::nullopt;
  const MatrixXd Ft = cholesky.matrixL().solve(B.transpose());
  return MatrixXd(Ft.transpose() * Ft);
}

}  // namespace

// --- Public functions --------------------------------------------------------------------------

CareProblem parse_care_problem(std::string_view json_text, std::string_view source) {
  const json root = parse_json(json_text, source);
  if (!root.is_object()) {
    throw InputError(std::string(source) +
                     ": the top level must be a JSON object with keys "
                     "'A', 'Q' and 'B' with 'R', or 'G'");
  }
  CareProblem problem;
  problem.id = optional_text(root, "id");
  problem.name = optional_text(root, "name");
  problem.A = matrix_from_json(required(root, "A", source), "A", source);
  const Index n = problem.A.rows();
  if (n == 0 || problem.A.cols() != n) {
    throw InputError(std::string(source) + ": 'A' is " + dims(problem.A) +
                     ", must be square and not empty");
  }
  problem.Q = matrix_from_json(required(root, "Q", source), "Q", source);
  require_shape(problem.Q, n, n, "Q", source, "like A");
  const bool has_b = root.contains("B") && !root["B"].is_null();
  const bool has_r = root.contains("R") && !root["R"].is_null();
  if (has_b || has_r) {
    problem.B = matrix_from_json(required(root, "B", source, " ('R' is given)"), "B", source);
    problem.R = matrix_from_json(required(root, "R", source, " ('B' is given)"), "R", source);
    if (problem.B.rows() != n) {
      throw InputError(std::string(source) + ": 'B' has " + std::to_string(problem.B.rows()) +
                       " rows, must have n = " + std::to_string(n) + " like A");
    }
    const Index m = problem.B.cols();
    if (m == 0) throw InputError(std::string(source) + ": 'B' has no columns");
    require_shape(problem.R, m, m, "R", source,
                  "(m×m, m = " + std::to_string(m) + " columns of B)");
  } else {
    problem.G =
        matrix_from_json(required(root, "G", source, " (give 'B' and 'R', or 'G')"), "G", source);
    require_shape(problem.G, n, n, "G", source, "like A");
  }
  const auto terminal = root.find("Qf");
  if (terminal != root.end() && !terminal->is_null()) {
    MatrixXd Qf = matrix_from_json(*terminal, "Qf", source);
    require_shape(Qf, n, n, "Qf", source, "like A");
    problem.Qf = std::move(Qf);
  }
  const auto exact = root.find("X_exact");
  if (exact != root.end() && !exact->is_null()) {
    MatrixXd X = matrix_from_json(*exact, "X_exact", source);
    require_shape(X, n, n, "X_exact", source, "like A");
    problem.X_exact = std::move(X);
  }
  return problem;
}

CareProblem read_care_problem(std::istream& in, std::string_view source) {
  return parse_care_problem(read_all(in), source);
}

CareProblem read_care_problem(const std::filesystem::path& path) {
  return parse_care_problem(read_file(path), path.string());
}

MatrixXd parse_care_start(std::string_view json_text, std::string_view source) {
  const json root = parse_json(json_text, source);
  if (!root.is_object()) {
    throw InputError(std::string(source) + ": the top level must be a JSON object with key 'X'");
  }
  MatrixXd X = matrix_from_json(required(root, "X", source), "X", source);
  if (X.rows() == 0 || X.cols() != X.rows()) {
    throw InputError(std::string(source) + ": 'X' is " + dims(X) +
                     ", must be square and not empty");
  }
  return X;
}

MatrixXd read_care_start(const std::filesystem::path& path) {
  return parse_care_start(read_file(path), path.string());
}

void write_care_problem(std::ostream& out, const MatrixRef& A, const MatrixRef& B,
                        const MatrixRef& R, const MatrixRef& Q) {
  check_problem_shapes(A, B, R, Q);
  const std::optional<MatrixXd> G = formed_g(B, R);
  out << "{\n  \"n\": " << A.rows() << ",\n  \"m\": " << B.cols() << ",\n";
  write_matrix(out, "A", A, false);
  write_matrix(out, "B", B, false);
  write_matrix(out, "R", R, false);
  write_matrix(out, "Q", Q, !G.has_value());
  if (G) write_matrix(out, "G", *G, true);
  out << "}\n";
}

void write_care_problem(const std::filesystem::path& path, const MatrixRef& A, const MatrixRef& B,
                        const MatrixRef& R, const MatrixRef& Q) {
  std::ofstream out = open_for_writing(path);
  write_care_problem(out, A, B, R, Q);
  check_written(out, path);
}

void write_care_problem(std::ostream& out, const CareProblem& problem) {
  out << "{\n";
  if (!problem.id.empty()) out << "  \"id\": " << quoted(problem.id) << ",\n";
  if (!problem.name.empty()) out << "  \"name\": " << quoted(problem.name) << ",\n";
  out << "  \"n\": " << problem.A.rows() << ",\n  \"m\": " << problem.B.cols() << ",\n";
  write_matrix(out, "A", problem.A, false);
  if (problem.has_input_matrices()) {
    write_matrix(out, "B", problem.B, false);
    write_matrix(out, "R", problem.R, false);
  } else {
    write_matrix(out, "G", problem.G, false);
  }
  write_matrix(out, "Q", problem.Q, !problem.X_exact.has_value() && !problem.Qf.has_value());
  if (problem.Qf) write_matrix(out, "Qf", *problem.Qf, !problem.X_exact.has_value());
  if (problem.X_exact) write_matrix(out, "X_exact", *problem.X_exact, true);
  out << "}\n";
}

void write_care_problem(const std::filesystem::path& path, const CareProblem& problem) {
  std::ofstream out = open_for_writing(path);
  write_care_problem(out, problem);
  check_written(out, path);
}

void write_care_result(std::ostream& out, const CareResult& result,
                       std::optional<double> error_vs_exact) {
  auto figure = [&](const char* key, double value) {
    out << "  " << quoted(key) << ": ";
    write_number(out, value, true);
    out << ",\n";
  };
  out << "{\n";
  out << "  \"status\": " << quoted(to_string(result.status)) << ",\n";
  out << "  \"message\": " << quoted(result.message) << ",\n";
  out << "  \"warning\": "
      << (result.warning.empty() ? std::string("null") : quoted(std::string_view(result.warning)))
      << ",\n";
  out << "  \"method\": " << quoted(to_string(result.method)) << ",\n";
  out << "  \"direct_route\": "
      << (result.direct_route ? quoted(to_string(*result.direct_route)) : "null") << ",\n";
  out << "  \"n\": " << result.X.rows() << ",\n";
  write_matrix(out, "X", result.X, false);
  if (result.K.size() > 0) write_matrix(out, "K", result.K, false);
  figure("relative_residual", result.relative_residual);
  out << "  \"residual_in_extended_precision\": "
      << (result.residual_in_extended_precision ? "true" : "false") << ",\n";
  figure("unrefined_relative_residual", result.unrefined_relative_residual);
  figure("closed_loop_spectral_abscissa", result.closed_loop_spectral_abscissa);
  out << "  \"iterations\": " << result.iterations << ",\n";
  figure("seconds", result.seconds);
  figure("rcond_R", result.rcond_R);
  figure("rcond_U11", result.rcond_U11);
  figure("hamiltonian_gap", result.hamiltonian_gap);
  figure("stability_margin", result.stability_margin);
  figure("condition_estimate", result.condition_estimate);
  out << "  \"certificate\": " << quoted(to_string(result.certificate)) << ",\n";
  out << "  \"error_vs_exact\": ";
  write_number(out, error_vs_exact.value_or(std::numeric_limits<double>::quiet_NaN()), true);
  out << "\n}\n";
}

void write_riccati_differential_result(std::ostream& out, const RiccatiDifferentialResult& result,
                                       double horizon, bool whole_trajectory) {
  auto figure = [&](const char* key, double value, bool last = false) {
    out << "  " << quoted(key) << ": ";
    write_number(out, value, true);
    out << (last ? "\n" : ",\n");
  };
  auto matrices = [&](const char* key, const std::vector<MatrixXd>& list) {
    out << "  " << quoted(key) << ": [";
    for (std::size_t k = 0; k < list.size(); ++k) {
      out << (k == 0 ? "\n    [" : ",\n    [");
      for (Index i = 0; i < list[k].rows(); ++i) {
        out << (i == 0 ? "[" : ", [");
        for (Index j = 0; j < list[k].cols(); ++j) {
          if (j > 0) out << ", ";
          write_number(out, list[k](i, j));
        }
        out << ']';
      }
      out << ']';
    }
    out << (list.empty() ? "],\n" : "\n  ],\n");
  };
  std::size_t initial = result.times.size();  // the index of t = 0, if requested
  for (std::size_t k = 0; k < result.times.size() && initial == result.times.size(); ++k) {
    if (result.times[k] == 0) initial = k;
  }
  const Index n = result.X.empty() ? result.care.X.rows() : result.X.front().rows();
  out << "{\n  \"status\": \"success\",\n";
  out << "  \"message\": "
      << (result.message.empty() ? std::string("null") : quoted(std::string_view(result.message)))
      << ",\n";
  out << "  \"method\": " << quoted(to_string(result.method)) << ",\n";
  figure("horizon", horizon);
  out << "  \"n\": " << n << ",\n";
  if (initial < result.X.size()) {
    write_matrix(out, "X", result.X[initial], false);
    if (initial < result.K.size()) write_matrix(out, "K", result.K[initial], false);
  }
  if (whole_trajectory) {
    out << "  \"times\": [";
    for (std::size_t k = 0; k < result.times.size(); ++k) {
      if (k > 0) out << ", ";
      write_number(out, result.times[k]);
    }
    out << "],\n";
    matrices("X_t", result.X);
    if (!result.K.empty()) matrices("K_t", result.K);
  }
  figure("closed_form_error_estimate", result.closed_form_error_estimate);
  out << "  \"hamiltonian_steps\": " << result.hamiltonian_steps << ",\n";
  const bool have_infinity = result.care_tried && result.care.ok();
  out << "  \"care_status\": "
      << (result.care_tried ? quoted(to_string(result.care.status)) : std::string("null")) << ",\n";
  if (have_infinity) write_matrix(out, "X_infinity", result.care.X, false);
  figure("care_relative_residual",
         have_infinity ? result.care.relative_residual : std::numeric_limits<double>::quiet_NaN());
  // ‖X(0) − X∞‖_F / ‖X∞‖_F: how far the horizon is from the infinite one.
  const bool compare = have_infinity && initial < result.X.size() && result.care.X.norm() > 0;
  figure("distance_to_care_solution",
         compare ? (result.X[initial] - result.care.X).norm() / result.care.X.norm()
                 : std::numeric_limits<double>::quiet_NaN());
  figure("seconds", result.seconds, true);
  out << "}\n";
}

void write_care_result(const std::filesystem::path& path, const CareResult& result,
                       std::optional<double> error_vs_exact) {
  std::ofstream out = open_for_writing(path);
  write_care_result(out, result, error_vs_exact);
  check_written(out, path);
}

}  // namespace rotorbeam
