#include "rotorbeam/control/sdre_controller.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {

// 3-point Gauss–Legendre on [0, 1] for the secant coefficient (docs/model.md (D50)).
constexpr double kSecantNodes[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double kSecantWeights[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

std::string number(double value) { return format_significant(value, 4); }

}  // namespace

SdreController::SdreController(const ControlOptions& options, const Dynamics& plant,
                               std::unique_ptr<Dynamics> model,
                               const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                               RiccatiExportSink export_sink)
    : options_(options),
      plant_(plant),
      owned_model_(std::move(model)),
      model_(owned_model_ ? owned_model_.get() : &plant),
      model_workspace_(model_->make_workspace()),
      force_and_torque_(options.inputs == ControlInputs::force_and_torque),
      initial_angle_(initial_state[state_index::kAngle]),
      initial_speed_(initial_state[state_index::kAngularVelocity]),
      initial_height_(initial_state[state_index::kHeight]),
      export_sink_(std::move(export_sink)),
      pending_exports_(options.export_riccati_at) {
  options_.validate();
  std::sort(pending_exports_.begin(), pending_exports_.end());
  const int n = model_->num_beam_coordinates();
  // z = [(h − h_d, ḣ,) ξ, θ̇ − ω_d, c_1 − c*_1, ċ_1, …]: a selection of the model state
  // (ξ sits where θ is, since ξ = θ − θ_d).
  if (force_and_torque_) z_indices_ = {state_index::kHeight, state_index::kClimbRate};
  z_indices_.push_back(state_index::kAngle);
  z_indices_.push_back(state_index::kAngularVelocity);
  for (int k = 0; k < 2 * n; ++k) z_indices_.push_back(state_index::kFirstBeam + k);
  input_columns_ = force_and_torque_ ? std::vector<int>{input_index::kForce, input_index::kTorque}
                                     : std::vector<int>{input_index::kTorque};

  // Weights (docs/model.md §10, (D51)): per coordinate (the paper's), or of (1/L)∫v² and (1/L)∫v̇².
  const Eigen::VectorXd integral = model_->integral_weights() / model_->parameters().length;
  const bool by_integral = options_.beam_weighting == BeamWeighting::integral;
  state_weights_.resize(static_cast<Eigen::Index>(z_indices_.size()));
  Eigen::Index i = 0;
  if (force_and_torque_) {
    state_weights_[i++] = options_.q_height;
    state_weights_[i++] = options_.q_climb_rate;
  }
  state_weights_[i++] = options_.q_angle;
  state_weights_[i++] = options_.q_speed;
  for (int k = 0; k < n; ++k) {
    const double scale = by_integral ? integral[k] : 1.0;
    state_weights_[i++] = options_.q_deflection * scale;
    state_weights_[i++] = options_.q_deflection_rate * scale;
  }
  // Every update's relative residual is at most 1e-10: the previous solution is
  // reused while it meets that on the new matrices, else Newton–Kleinman refines it.
  care_options_.tolerance = 1e-10;
  care_options_.acceptable_residual = 1e-9;
  // The controller uses K, not digits of X beyond what the residual bound implies: the cold
  // solve is refined only while its residual exceeds the tolerance, and never on in long
  // double for X's forward accuracy alone (that was half of an FD N = 21 cold solve); the
  // warm updates that follow refine X at every step anyway.
  care_options_.correction_tolerance = 1e-6;
  care_options_.refine_converged = false;
  workspace_.resize(static_cast<Eigen::Index>(z_indices_.size()),
                    static_cast<Eigen::Index>(input_columns_.size()));
}

double SdreController::reference_speed(double time) const {
  if (options_.ramp_time <= 0.0 || time >= options_.ramp_time) return options_.omega_ref;
  return initial_speed_ + (options_.omega_ref - initial_speed_) * time / options_.ramp_time;
}

double SdreController::reference_angle(double time) const {
  // θ_d(t) = θ(0) + ∫₀ᵗ ω_d dt, in closed form for the linear ramp.
  const double ramp = options_.ramp_time;
  if (ramp <= 0.0) return initial_angle_ + options_.omega_ref * time;
  const double delta = options_.omega_ref - initial_speed_;
  if (time < ramp) return initial_angle_ + initial_speed_ * time + 0.5 * delta * time * time / ramp;
  return initial_angle_ + initial_speed_ * ramp + 0.5 * delta * ramp +
         options_.omega_ref * (time - ramp);
}

void SdreController::map_to_model(const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                                  Eigen::Ref<Eigen::VectorXd> model_state) const {
  if (model_ == &plant_) {
    model_state = plant_state;
    return;
  }
  model_state.head(state_index::kFirstBeam) = plant_state.head(state_index::kFirstBeam);
  const Eigen::VectorXd deflection =
      model_->coordinates_from_shape([&](double x) { return plant_.deflection(plant_state, x); });
  const Eigen::VectorXd rate = model_->coordinates_from_shape(
      [&](double x) { return plant_.deflection_rate(plant_state, x); });
  for (Eigen::Index k = 0; k < deflection.size(); ++k) {
    model_state[state_index::beam_coordinate(static_cast<int>(k))] = deflection[k];
    model_state[state_index::beam_velocity(static_cast<int>(k))] = rate[k];
  }
}

SdreDesign SdreController::design(double time,
                                  const Eigen::Ref<const Eigen::VectorXd>& plant_state) const {
  return design(time, plant_state, *model_->make_workspace());
}

SdreDesign SdreController::design(double time, const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                                  DynamicsWorkspace& model_workspace) const {
  SdreDesign d;
  d.time = time;
  d.omega_ref = reference_speed(time);
  d.climb_rate_ref = options_.climb_rate_reference(time);
  d.height_ref = initial_height_ + options_.height_reference_offset(time);
  d.model_state.resize(model_->num_states());
  map_to_model(plant_state, d.model_state);
  // d/dt (θ̇ − ω_d) = θ̈ − ω̇_d while the reference ramps.
  const double omega_rate = options_.ramp_time > 0.0 && time < options_.ramp_time
                                ? (options_.omega_ref - initial_speed_) / options_.ramp_time
                                : 0.0;
  Eigen::VectorXd trim_state, feedforward_full;
  trim_and_error(reference_angle(time), d, trim_state, feedforward_full, model_workspace);
  linearize(trim_state, feedforward_full, omega_rate, d, model_workspace);
  return d;
}

SdreDesign SdreController::design_at_trim(double speed) const {
  const std::unique_ptr<DynamicsWorkspace> workspace = model_->make_workspace();
  SdreDesign d;
  d.omega_ref = speed;
  d.height_ref = initial_height_;
  // The hover trim at `speed`: θ̇ = ω, c = c*, ċ = 0, h = h(0), ḣ = 0, θ = θ(0) (ξ = 0).
  TrimState trim;
  model_->trim(speed, 0.0, force_and_torque_, trim, *workspace);
  d.model_state = Eigen::VectorXd::Zero(model_->num_states());
  d.model_state[state_index::kHeight] = initial_height_;
  d.model_state[state_index::kAngle] = initial_angle_;
  d.model_state[state_index::kAngularVelocity] = speed;
  for (int k = 0; k < model_->num_beam_coordinates(); ++k)
    d.model_state[state_index::beam_coordinate(k)] = trim.beam_coordinates[k];
  Eigen::VectorXd trim_state, feedforward_full;
  trim_and_error(initial_angle_, d, trim_state, feedforward_full, *workspace);
  linearize(trim_state, feedforward_full, 0.0, d, *workspace);
  return d;
}

void SdreController::error_state(double time, const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                                 Eigen::VectorXd& z, Eigen::VectorXd& feedforward) {
  SdreDesign d;
  d.time = time;
  d.omega_ref = reference_speed(time);
  d.climb_rate_ref = options_.climb_rate_reference(time);
  d.height_ref = initial_height_ + options_.height_reference_offset(time);
  d.model_state.resize(model_->num_states());
  map_to_model(plant_state, d.model_state);
  Eigen::VectorXd trim_state, feedforward_full;
  trim_and_error(reference_angle(time), d, trim_state, feedforward_full, *model_workspace_);
  z = std::move(d.z);
  feedforward.resize(static_cast<Eigen::Index>(input_columns_.size()));
  for (std::size_t j = 0; j < input_columns_.size(); ++j)
    feedforward[static_cast<Eigen::Index>(j)] = feedforward_full[input_columns_[j]];
}

void SdreController::trim_and_error(double theta_ref, SdreDesign& d, Eigen::VectorXd& trim_state,
                                    Eigen::VectorXd& feedforward_full,
                                    DynamicsWorkspace& model_workspace) const {
  const Eigen::Index nz = static_cast<Eigen::Index>(z_indices_.size());
  // 1. Trim at ω_d (with [F, T] at the reference ḣ_d, since ḣ is then part of z).
  const double trim_climb_rate =
      force_and_torque_ ? d.climb_rate_ref : d.model_state[state_index::kClimbRate];
  model_->trim(d.omega_ref, trim_climb_rate, force_and_torque_, d.trim, model_workspace);
  feedforward_full.resize(input_index::kCount);
  feedforward_full << d.trim.force, d.trim.torque;

  // 2. z, and the state x*(at z = 0) it is measured from.
  trim_state = d.model_state;
  trim_state[state_index::kAngle] = theta_ref;
  trim_state[state_index::kAngularVelocity] = d.omega_ref;
  for (int k = 0; k < model_->num_beam_coordinates(); ++k) {
    trim_state[state_index::beam_coordinate(k)] = d.trim.beam_coordinates[k];
    trim_state[state_index::beam_velocity(k)] = 0.0;
  }
  if (force_and_torque_) {
    trim_state[state_index::kHeight] = d.height_ref;
    trim_state[state_index::kClimbRate] = d.climb_rate_ref;
  }
  d.z.resize(nz);
  for (Eigen::Index i = 0; i < nz; ++i)
    d.z[i] = d.model_state[z_indices_[i]] - trim_state[z_indices_[i]];
}

void SdreController::linearize(const Eigen::VectorXd& trim_state,
                               const Eigen::VectorXd& feedforward_full, double omega_rate,
                               SdreDesign& d, DynamicsWorkspace& model_workspace) const {
  const int nx = model_->num_states();
  const Eigen::Index nz = static_cast<Eigen::Index>(z_indices_.size());
  const Eigen::Index nu = static_cast<Eigen::Index>(input_columns_.size());
  // 3. A(z): the Jacobian of the model's dynamics in the z coordinates, averaged along the
  // segment from x* to x (secant) or taken at x (pointwise).
  Eigen::MatrixXd jacobian(nx, nx);
  d.A = Eigen::MatrixXd::Zero(nz, nz);
  const bool secant = options_.sdc == SdcMethod::secant;
  for (int q = 0; q < (secant ? 3 : 1); ++q) {
    const double s = secant ? kSecantNodes[q] : 1.0;
    const double weight = secant ? kSecantWeights[q] : 1.0;
    Eigen::VectorXd point = d.model_state;
    for (Eigen::Index i = 0; i < nz; ++i)
      point[z_indices_[i]] = trim_state[z_indices_[i]] + s * d.z[i];
    model_->state_jacobian(point, feedforward_full, jacobian, model_workspace);
    for (Eigen::Index i = 0; i < nz; ++i) {
      for (Eigen::Index j = 0; j < nz; ++j)
        d.A(i, j) += weight * jacobian(z_indices_[i], z_indices_[j]);
    }
  }

  // φ(z) = ż at u = u_ff; the ξ row is θ̇ − ω_d.
  Eigen::VectorXd derivative(nx);
  model_->derivative(d.model_state, feedforward_full, derivative, model_workspace);
  d.phi.resize(nz);
  for (Eigen::Index i = 0; i < nz; ++i) d.phi[i] = derivative[z_indices_[i]];
  d.phi[force_and_torque_ ? 2 : 0] -= d.omega_ref;
  if (force_and_torque_) d.phi[0] -= d.climb_rate_ref;  // d/dt (h − h_d) = ḣ − ḣ_d
  d.phi[force_and_torque_ ? 3 : 1] -= omega_rate;

  // B(x) = [0; M(q)⁻¹ B_q] at the measured state.
  Eigen::MatrixXd input_matrix(nx, input_index::kCount);
  model_->input_matrix(d.model_state, input_matrix, model_workspace);
  d.B.resize(nz, nu);
  d.feedforward.resize(nu);
  for (Eigen::Index j = 0; j < nu; ++j) {
    for (Eigen::Index i = 0; i < nz; ++i)
      d.B(i, j) = input_matrix(z_indices_[i], input_columns_[j]);
    d.feedforward[j] = feedforward_full[input_columns_[j]];
  }
  d.Q = state_weights_.asDiagonal();
  d.R = Eigen::MatrixXd::Zero(nu, nu);
  for (Eigen::Index j = 0; j < nu; ++j) {
    d.R(j, j) = input_columns_[j] == input_index::kTorque ? options_.r_torque : options_.r_force;
  }
}

void SdreController::update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                            Eigen::Ref<Eigen::VectorXd> input) {
  const SdreDesign& d = solve(time, state);
  apply_feedback(d.feedforward, riccati_.K, d.z, input);
  if (first_update_time_ < 0.0) {
    first_update_time_ = time;
    if (options_.rate_hz > 0.0) check_sampled_loop(d.A, d.B, riccati_.K);
  }
}

const SdreDesign& SdreController::solve(double time,
                                        const Eigen::Ref<const Eigen::VectorXd>& state) {
  last_design_ = design(time, state, *model_workspace_);
  const SdreDesign& d = last_design_;

  const auto start = std::chrono::steady_clock::now();
  const bool cold = !have_solution_ || options_.riccati == RiccatiUpdate::direct;
  if (cold) {
    solve_care(d.A, d.B, d.R, d.Q, care_options_, workspace_, riccati_);
  } else {
    solve_care_newton(d.A, d.B, d.R, d.Q, riccati_.X, care_options_, workspace_, riccati_);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++solves_;
  solver_seconds_ += seconds;
  if (riccati_.certificate == CareCertificate::lyapunov) ++lyapunov_certificates_;
  lyapunov_solves_ += riccati_.iterations;
  switch (riccati_.method) {
    case CareMethod::reused:
      ++reused_;
      warm_seconds_ += seconds;
      break;
    case CareMethod::newton:
      ++newton_updates_;
      warm_seconds_ += seconds;
      break;
    case CareMethod::chord:
      ++chord_updates_;
      warm_seconds_ += seconds;
      break;
    case CareMethod::extrapolated:
      ++extrapolated_;
      warm_seconds_ += seconds;
      break;
    case CareMethod::newton_fallback_direct:
      ++fallbacks_;
      ++direct_solves_;
      break;
    default:
      ++direct_solves_;
      direct_seconds_ += seconds;
      break;
  }
  if (!riccati_.ok()) {
    have_solution_ = false;
    std::string why = std::string("the SDRE Riccati equation has no stabilizing solution (") +
                      to_string(riccati_.status) + ": " + riccati_.message + ")";
    if (std::abs(model_->parameters().angle_of_attack) < 1e-12) {
      why +=
          "; at beam.alpha_deg = 0 the hub torque does not reach the flap motion "
          "(the coupling −sin α ∫ρA(r+x)v̈ vanishes) and there is no air load to damp it, so "
          "the beam is not controllable from the hub: use a nonzero beam.alpha_deg";
    }
    throw RunError(why);
  }
  have_solution_ = true;
  worst_residual_ = std::max(worst_residual_, riccati_.relative_residual);
  while (!pending_exports_.empty() && time >= pending_exports_.front() - 1e-12) {
    if (export_sink_) export_sink_(d.time, d.A, d.B, d.R, d.Q);
    pending_exports_.erase(pending_exports_.begin());
  }
  return d;
}

void SdreController::apply_feedback(const Eigen::VectorXd& feedforward, const Eigen::MatrixXd& K,
                                    const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> input) {
  const Eigen::VectorXd feedback = -K * z;
  input.setZero();
  for (std::size_t j = 0; j < input_columns_.size(); ++j) {
    input[input_columns_[j]] =
        feedforward[static_cast<Eigen::Index>(j)] + feedback[static_cast<Eigen::Index>(j)];
  }
  if (options_.torque_limit > 0.0 &&
      std::abs(input[input_index::kTorque]) > options_.torque_limit) {
    input[input_index::kTorque] = std::copysign(options_.torque_limit, input[input_index::kTorque]);
    ++saturated_updates_;
  }
  max_abs_torque_ = std::max(max_abs_torque_, std::abs(input[input_index::kTorque]));
  max_abs_force_ = std::max(max_abs_force_, std::abs(input[input_index::kForce]));
}

// A slow control rate holds u = −K z(t_k) over T = 1/rate. At the design point the sampled
// loop is z_{k+1} = (e^{AT} − Γ K) z_k, Γ = ∫₀ᵀ e^{As} ds B; it must have spectral radius < 1.
void SdreController::check_sampled_loop(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& K) const {
  const double period = 1.0 / options_.rate_hz;
  const Eigen::Index nz = A.rows(), nu = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(nz + nu, nz + nu);
  augmented.topLeftCorner(nz, nz) = A * period;
  augmented.topRightCorner(nz, nu) = B * period;
  const Eigen::MatrixXd exponential = augmented.exp();
  const Eigen::MatrixXd transition =
      exponential.topLeftCorner(nz, nz) - exponential.topRightCorner(nz, nu) * K;
  const double radius = transition.eigenvalues().cwiseAbs().maxCoeff();
  if (radius >= 1.0) {
    const double fastest = (A - B * K).eigenvalues().cwiseAbs().maxCoeff();
    throw RunError(
        "control.rate_hz = " + number(options_.rate_hz) +
        ": the sampled closed loop is unstable at the design point (spectral radius " +
        number(radius) + " of its transition matrix over one hold of " + number(period) +
        " s); the continuous design's fastest closed-loop pole is at |λ| = " + number(fastest) +
        " 1/s. Raise control.rate_hz (0 = every step), or design on a reduced model "
        "([control.model], e.g. method = \"assumed-modes\", modes = 2)");
  }
}

ControllerStatistics SdreController::statistics() const {
  SdreStatistics s;
  s.model = model_->method();
  s.model_beam_coordinates = model_->num_beam_coordinates();
  s.controller_states = static_cast<int>(z_indices_.size());
  s.inputs = options_.inputs;
  s.riccati_solves = solves_;
  s.direct_solves = direct_solves_;
  s.newton_updates = newton_updates_;
  s.chord_updates = chord_updates_;
  s.extrapolated_solutions = extrapolated_;
  s.reused_solutions = reused_;
  s.lyapunov_certificates = lyapunov_certificates_;
  s.lyapunov_solves = lyapunov_solves_;
  s.newton_fallbacks = fallbacks_;
  s.worst_relative_residual = worst_residual_;
  s.solver_seconds = solver_seconds_;
  s.mean_direct_seconds =
      direct_solves_ > 0 ? direct_seconds_ / std::max(1L, direct_solves_ - fallbacks_) : 0.0;
  const long warm_updates = newton_updates_ + chord_updates_ + extrapolated_ + reused_;
  s.mean_warm_seconds = warm_updates > 0 ? warm_seconds_ / static_cast<double>(warm_updates) : 0.0;
  s.max_abs_torque = max_abs_torque_;
  s.max_abs_force = max_abs_force_;
  s.saturated_updates = saturated_updates_;
  return {.sdre = s};
}

}  // namespace rotorbeam
