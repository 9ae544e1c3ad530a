// The Riccati solver (care/riccati.hpp) on NumPy matrices: the direct solve or Newton–Kleinman
// from a start, every figure of CareResult, and the Lyapunov certificate of the result; the
// Riccati differential equation (care/riccati_differential.hpp) as a stack of X(t).
#include "bindings.hpp"
#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/care/riccati_differential.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam::python {

namespace {

CareDirectRoute route_named(const std::string& name) {
  for (CareDirectRoute route : {CareDirectRoute::automatic, CareDirectRoute::hamiltonian_schur,
                                CareDirectRoute::extended_pencil_qz}) {
    if (name == to_string(route)) return route;
  }
  throw InputError(
      "route = \"" + name +
      "\": expected \"automatic\", \"hamiltonian-schur\" (SLICOT SB02MD) or \"extended-pencil-qz\" "
      "(SB02OD)");
}

// care(A, B, Q, R, method, initial, tolerance, balance, route) -> dict of CareResult's fields.
py::dict care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R, const std::string& method,
              const std::optional<Eigen::MatrixXd>& initial, std::optional<double> tolerance,
              bool balance, const std::string& route) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const auto shape = [](const Eigen::MatrixXd& M) {
    return "(" + std::to_string(M.rows()) + ", " + std::to_string(M.cols()) + ")";
  };
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m) {
    throw InputError("care: shapes A " + shape(A) + ", B " + shape(B) + ", Q " + shape(Q) + ", R " +
                     shape(R) + " do not fit: A n×n, B n×m, Q n×n, R m×m");
  }
  CareOptions options;
  if (tolerance) options.tolerance = *tolerance;
  options.balance = balance;
  options.direct_route = route_named(route);
  if (method == "newton-kleinman") options.warm_method = CareWarmMethod::newton_kleinman;
  options.validate();
  const bool warm = method == "newton" || method == "newton-kleinman";
  if (method != "direct" && !warm) {
    throw InputError("method = \"" + method +
                     "\": expected \"direct\", \"newton\" or \"newton-kleinman\"");
  }
  if (warm && !initial) {
    throw InputError("method = \"" + method +
                     "\" needs initial=: a stabilizing X0 (n×n) or gain K0 (m×n)");
  }
  if (initial && !warm)
    throw InputError("initial= is for method=\"newton\" or \"newton-kleinman\"");
  const bool from_gain = initial && initial->rows() == m && initial->cols() == n && m != n;
  if (initial && !from_gain && (initial->rows() != n || initial->cols() != n)) {
    throw InputError("initial " + shape(*initial) + ": expected X0 (n×n) or a gain K0 (m×n)");
  }
  CareResult result;
  LyapunovCertificate lyapunov;
  {
    py::gil_scoped_release release;
    if (!warm) {
      result = solve_care(A, B, R, Q, options);
    } else if (from_gain) {
      result = solve_care_newton_from_gain(A, B, R, Q, *initial, options);
    } else {
      result = solve_care_newton(A, B, R, Q, *initial, options);
    }
    if (result.ok()) lyapunov = lyapunov_certificate(A, B, R, Q, result.X);
  }
  py::dict out;
  out["status"] = to_string(result.status);
  out["ok"] = result.ok();
  out["message"] = result.message;
  out["X"] = result.X;
  out["K"] = result.K;
  out["relative_residual"] = result.relative_residual;
  out["unrefined_relative_residual"] = result.unrefined_relative_residual;
  out["closed_loop_spectral_abscissa"] = result.closed_loop_spectral_abscissa;
  out["certificate"] = to_string(result.certificate);
  out["lyapunov_certified"] = lyapunov.certified;
  out["method"] = to_string(result.method);
  out["direct_route"] =
      result.direct_route ? py::object(py::str(to_string(*result.direct_route))) : py::none();
  out["iterations"] = result.iterations;
  out["chord_steps"] = result.chord_steps;
  out["seconds"] = result.seconds;
  out["rcond_R"] = result.rcond_R;
  out["rcond_U11"] = result.rcond_U11;
  out["hamiltonian_gap"] = result.hamiltonian_gap;
  out["residual_in_extended_precision"] = result.residual_in_extended_precision;
  return out;
}

// riccati_differential(A, B, Q, R, Qf, t_f, times, method) -> (X stack (k, n, n), method used).
py::tuple riccati_differential(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                               const Eigen::MatrixXd& Qf, double horizon,
                               const std::vector<double>& times, const std::string& method) {
  RiccatiDifferentialOptions options;
  bool known = false;
  for (const auto candidate :
       {RiccatiDifferentialMethod::automatic, RiccatiDifferentialMethod::closed_form,
        RiccatiDifferentialMethod::hamiltonian_steps}) {
    if (method == to_string(candidate)) {
      options.method = candidate;
      known = true;
    }
  }
  if (!known) {
    throw InputError("method = \"" + method +
                     "\": expected \"automatic\", \"closed-form\" or \"hamiltonian-steps\"");
  }
  RiccatiDifferentialResult result;
  {
    py::gil_scoped_release release;
    result = solve_riccati_differential(A, B, R, Q, Qf, horizon, times, options);
  }
  const Eigen::Index n = A.rows();
  std::vector<double> values;
  values.reserve(result.X.size() * static_cast<std::size_t>(n * n));
  for (const Eigen::MatrixXd& X : result.X) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) values.push_back(X(i, j));
    }
  }
  py::array_t<double> stack =
      to_numpy(std::move(values), {static_cast<py::ssize_t>(result.X.size()),
                                   static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
  return py::make_tuple(stack, to_string(result.method));
}

}  // namespace

void bind_care(py::module_& m) {
  m.def("care", &care, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("method"),
        py::arg("initial"), py::arg("tolerance"), py::arg("balance"), py::arg("route"),
        "Riccati solve; see rotorbeam.care");
  m.def(
      "care_relative_residual",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R,
         const Eigen::MatrixXd& X) { return care_relative_residual(A, B, R, Q, X); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("X"),
      "‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / (2‖AᵀX‖_F + ‖XBR⁻¹BᵀX‖_F + ‖Q‖_F), in double precision");
  m.def("riccati_differential", &riccati_differential, py::arg("A"), py::arg("B"), py::arg("Q"),
        py::arg("R"), py::arg("Qf"), py::arg("t_f"), py::arg("times"), py::arg("method"),
        "Riccati differential equation; see rotorbeam.solve_riccati_differential");
}

}  // namespace rotorbeam::python
