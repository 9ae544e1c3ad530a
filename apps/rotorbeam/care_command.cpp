// `rotorbeam care`: solve one Riccati problem from a JSON file (format: care_problem.hpp) and
// write the solution with its figures of merit as JSON, to stdout or --out. With --horizon T,
// the Riccati differential equation over [0, T] instead (riccati_differential.hpp,
// docs/model.md §16): X(0), and X(t) at --times or --samples, with X(T) = the file's "Qf"
// (0 when absent).

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/care/riccati_differential.hpp"
#include "rotorbeam/config/number_list.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/care_json.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "support.hpp"

namespace rotorbeam::cli {

namespace {

/// --method: a direct solve, or Newton–Kleinman from a start.
enum class CareCommandMethod { direct, newton };

constexpr const char* to_string(CareCommandMethod method) {
  switch (method) {
    case CareCommandMethod::direct:
      return "direct";
    case CareCommandMethod::newton:
      return "newton";
  }
  return "?";
}

struct CareCommandOptions {
  std::string problem_path;
  std::string method = to_string(CareCommandMethod::direct);  ///< as given; checked by CLI11
  std::string initial_path;
  std::string out_path;
  CareOptions solver;
  std::optional<double> horizon;  ///< [s] --horizon: the differential equation over [0, T]
  std::string times;              ///< --times: a number list (number_list.hpp), [s]
  std::optional<int> samples;     ///< --samples N: N times from 0 to T
  std::string differential_method = to_string(RiccatiDifferentialMethod::automatic);
};

constexpr RiccatiDifferentialMethod kDifferentialMethods[] = {
    RiccatiDifferentialMethod::automatic, RiccatiDifferentialMethod::closed_form,
    RiccatiDifferentialMethod::hamiltonian_steps};

constexpr CareCommandMethod kCareCommandMethods[] = {CareCommandMethod::direct,
                                                     CareCommandMethod::newton};

/// --method's value (CLI11 has already refused any other name).
CareCommandMethod parse_method(const std::string& name) {
  for (const CareCommandMethod method : kCareCommandMethods) {
    if (name == to_string(method)) return method;
  }
  throw InputError("--method " + name + ": expected direct or newton");
}

/// Writes `text` to stdout or atomically to --out.
void write_output(const CareCommandOptions& options, const std::string& text) {
  if (options.out_path.empty()) {
    std::cout << text << std::flush;
    return;
  }
  try {
    write_text_atomically(options.out_path, text);
  } catch (const RunError& failure) {  // as before: a path that cannot be written is bad input
    throw InputError(std::string("--out: ") + failure.what());
  }
}

/// The times of --times or --samples (checked against the horizon by the solver), else t = 0.
std::vector<double> requested_times(const CareCommandOptions& options, double horizon) {
  if (!options.times.empty() && options.samples) {
    throw InputError("--times and --samples both given: choose one");
  }
  if (options.samples) {
    if (*options.samples < 2) {
      throw InputError("--samples " + std::to_string(*options.samples) +
                       ": at least 2 (the times 0 and the horizon)");
    }
    std::vector<double> times;
    for (int k = 0; k < *options.samples; ++k) {
      times.push_back(k == *options.samples - 1 ? horizon : horizon * k / (*options.samples - 1));
    }
    return times;
  }
  if (!options.times.empty()) {
    std::vector<double> times = parse_number_list(options.times, "--times");
    for (const double t : times) {
      if (!(t >= 0 && t <= horizon)) {
        throw InputError("--times: " + fmt::format("{:g}", t) +
                         " s is outside [0, --horizon] = [0, " + fmt::format("{:g}", horizon) +
                         "] s");
      }
    }
    return times;
  }
  return {0.0};
}

RiccatiDifferentialMethod parse_differential_method(const std::string& name) {
  for (const RiccatiDifferentialMethod method : kDifferentialMethods) {
    if (name == to_string(method)) return method;
  }
  throw InputError("--differential-method " + name +
                   ": expected automatic, closed-form or hamiltonian-steps");
}

/// --horizon T: the differential equation, X(T) = the problem's "Qf" (0 when absent).
void run_differential(const CareCommandOptions& options, const CareProblem& problem,
                      const std::atomic<bool>& stop) {
  const double horizon = *options.horizon;
  if (!(std::isfinite(horizon) && horizon > 0)) {
    throw InputError("--horizon " + fmt::format("{:g}", horizon) + ": must be a positive time [s]");
  }
  if (parse_method(options.method) != CareCommandMethod::direct || !options.initial_path.empty()) {
    throw InputError("--method newton and --initial are for the algebraic equation, not --horizon");
  }
  const std::vector<double> times = requested_times(options, horizon);
  RiccatiDifferentialOptions settings;
  settings.care = options.solver;
  settings.method = parse_differential_method(options.differential_method);
  const Eigen::Index n = problem.num_states();
  const Eigen::MatrixXd Qf = problem.Qf.value_or(Eigen::MatrixXd::Zero(n, n));
  const RiccatiDifferentialResult result =
      problem.has_input_matrices()
          ? solve_riccati_differential(problem.A, problem.B, problem.R, problem.Q, Qf, horizon,
                                       times, settings)
          : solve_riccati_differential_with_g(problem.A, problem.G, problem.Q, Qf, horizon, times,
                                              settings);
  if (stop.load()) throw RunError("interrupted: the Riccati solve was stopped; nothing written");
  std::ostringstream text;
  write_riccati_differential_result(text, result, horizon,
                                    !options.times.empty() || options.samples.has_value());
  write_output(options, text.str());
}

void run_care_command(const CareCommandOptions& options) {
  options.solver.validate();
  // SIGTERM/SIGINT: the solve (LAPACK/SLICOT calls, not interruptible) runs to its end, then
  // nothing is written and the exit status is 1; a second signal ends the process at once.
  const std::atomic<bool>& stop = stop_on_signals();
  const auto check_stop = [&stop] {
    if (stop.load()) throw RunError("interrupted: the Riccati solve was stopped; nothing written");
  };
  const CareProblem problem = read_care_problem(options.problem_path);
  check_stop();
  if (options.horizon) return run_differential(options, problem, stop);
  if (!options.times.empty() || options.samples) {
    throw InputError("--times and --samples need --horizon (the differential equation)");
  }
  std::optional<Eigen::MatrixXd> start;
  if (parse_method(options.method) == CareCommandMethod::newton) {
    if (options.initial_path.empty()) {
      // X0 = 0 is stabilizing exactly when A is stable; otherwise the solver falls back to the
      // direct solve and says so.
      start = Eigen::MatrixXd::Zero(problem.num_states(), problem.num_states());
    } else {
      start = read_care_start(options.initial_path);
      if (start->rows() != problem.num_states()) {
        throw InputError(options.initial_path + ": 'X' is " + std::to_string(start->rows()) + "×" +
                         std::to_string(start->cols()) +
                         ", the problem has n = " + std::to_string(problem.num_states()));
      }
    }
  } else if (!options.initial_path.empty()) {
    throw InputError("--initial is a start for --method newton, not for --method direct");
  }
  const CareResult result = solve_care_problem(problem, options.solver, start);
  check_stop();
  if (result.status == CareStatus::invalid_input) throw InputError(result.message);
  if (!result.ok()) {
    throw RunError(std::string("CARE ") + to_string(result.status) + ": " + result.message);
  }
  // A poorly conditioned solution is still verified: written, with the warning on stderr too.
  if (!result.warning.empty()) std::cerr << "rotorbeam care: warning: " << result.warning << "\n";
  const std::optional<double> error = error_vs_exact(problem, result.X);
  // Whole or not at all: the text first, then one write (stdout) or an atomic rename (--out).
  std::ostringstream text;
  write_care_result(text, result, error);
  check_stop();
  write_output(options, text.str());
}

}  // namespace

void add_care_command(CLI::App& app) {
  auto options = std::make_shared<CareCommandOptions>();
  CLI::App* care = app.add_subcommand(
      "care",
      "Solve the Riccati equation A'X + XA - XGX + Q = 0 (G = B R^-1 B') of a JSON problem "
      "(keys A, Q, and B with R, or G) and write X, K and the figures of merit as JSON");
  care->add_option("problem", options->problem_path, "Problem JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  care->add_option("--method", options->method,
                   "direct: balanced Schur/QZ solve plus Newton refinement; newton: "
                   "Newton-Kleinman from --initial (default X0 = 0), falling back to direct")
      ->check(CLI::IsMember(
          {to_string(CareCommandMethod::direct), to_string(CareCommandMethod::newton)}))
      ->capture_default_str();
  care->add_option("--initial", options->initial_path,
                   "Start for --method newton: JSON file {\"X\": [[...], ...]}")
      ->check(CLI::ExistingFile);
  care->add_option("--out", options->out_path, "Write the solution here instead of stdout");
  care->add_option("--tolerance", options->solver.tolerance,
                   "Target relative residual ||A'X + XA - XGX + Q||_F / "
                   "(2||A'X||_F + ||XGX||_F + ||Q||_F)")
      ->capture_default_str();
  care->add_option("--acceptable-residual", options->solver.acceptable_residual,
                   "A solution with a larger relative residual is a failure")
      ->capture_default_str();
  care->add_option("--horizon", options->horizon,
                   "Solve the Riccati differential equation -dX/dt = A'X + XA - XGX + Q over "
                   "[0, T] [s] instead, with X(T) = the problem's \"Qf\" (0 when absent); "
                   "writes X(0) and K(0)");
  care->add_option("--times", options->times,
                   "With --horizon: also X(t) at these times [s], \"a,b,c\" or \"A:B:N\"");
  care->add_option("--samples", options->samples,
                   "With --horizon: also X(t) at N equally spaced times from 0 to T");
  care->add_option("--differential-method", options->differential_method,
                   "With --horizon: automatic (closed form about the CARE solution when its "
                   "error estimate allows, else Hamiltonian steps), closed-form or "
                   "hamiltonian-steps")
      ->check(CLI::IsMember({to_string(RiccatiDifferentialMethod::automatic),
                             to_string(RiccatiDifferentialMethod::closed_form),
                             to_string(RiccatiDifferentialMethod::hamiltonian_steps)}))
      ->capture_default_str();
  care->callback([options] { run_care_command(*options); });
}

}  // namespace rotorbeam::cli
