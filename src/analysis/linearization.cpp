#include "rotorbeam/analysis/linearization.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/format.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/control/sdre_controller.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

std::vector<LinearMode> linear_modes(const HubBeamSystem& plant, const Eigen::MatrixXd& A,
                                     double speed) {
  const int n = plant.num_beam_coordinates();
  const Eigen::Index nx = A.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, true);
  const Eigen::VectorXcd& lambda = solver.eigenvalues();
  const double scale = lambda.cwiseAbs().maxCoeff();
  // The beam's shapes at the trim speed name the beam modes.
  RotatingFrequencies rotating(plant);
  const Eigen::MatrixXd& shapes = rotating.modes(speed).shapes;
  const Eigen::PartialPivLU<Eigen::MatrixXd> shapes_lu(shapes);

  std::vector<LinearMode> modes;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (lambda[i].imag() < 0.0) continue;  // one of each conjugate pair
    const Eigen::VectorXcd v = solver.eigenvectors().col(i);
    LinearMode mode;
    mode.eigenvalue = lambda[i];
    const double magnitude = std::abs(lambda[i]);
    const bool neutral = magnitude <= 1e-9 * std::max(1.0, scale);
    mode.frequency_hz = magnitude / (2.0 * std::numbers::pi);
    mode.damped_frequency_hz = std::abs(lambda[i].imag()) / (2.0 * std::numbers::pi);
    mode.damping_ratio = neutral ? 0.0 : -lambda[i].real() / magnitude;
    // Which states take part: participation factors p_k = |w_k v_k| (Pérez-Arriaga, Verghese &
    // Schweppe 1982), w the left eigenvector, by inverse iteration on (A − λ)ᵀ. A neutral mode
    // (the cyclic h and θ; a Jordan pair where the heave is undamped) is named by its shape.
    Eigen::VectorXd participation(nx);
    if (neutral) {
      participation = v.cwiseAbs2();
    } else {
      const std::complex<double> shift = lambda[i] * (1.0 + 1e-10);
      const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(
          (A.cast<std::complex<double>>() - shift * Eigen::MatrixXcd::Identity(nx, nx))
              .transpose());
      Eigen::VectorXcd w = Eigen::VectorXcd::Ones(nx);
      for (int iteration = 0; iteration < 3; ++iteration) w = lu.solve(w).normalized();
      participation = w.cwiseProduct(v).cwiseAbs();
    }
    const double heave =
        participation[state_index::kHeight] + participation[state_index::kClimbRate];
    const double spin =
        participation[state_index::kAngle] + participation[state_index::kAngularVelocity];
    const double beam_total = participation.tail(2 * n).sum();
    if (heave >= spin && heave >= beam_total) {
      mode.label = neutral ? "neutral (h)" : "heave";
    } else if (spin >= beam_total) {
      mode.label = neutral ? "neutral (theta)" : "spin";
    } else {
      // The beam mode whose shape carries most of the eigenvector's kinetic energy.
      Eigen::VectorXcd beam(n);
      for (int k = 0; k < n; ++k) beam[k] = v[state_index::beam_coordinate(k)];
      Eigen::Index dominant = 0;
      shapes_lu.solve(beam).cwiseAbs2().maxCoeff(&dominant);
      mode.label = "beam mode " + std::to_string(dominant + 1);
    }
    modes.push_back(mode);
  }
  std::sort(modes.begin(), modes.end(), [](const LinearMode& a, const LinearMode& b) {
    return a.frequency_hz < b.frequency_hz;
  });
  return modes;
}

Linearization linearize(const HubBeamSystem& plant, double speed, const ControlOptions* control) {
  if (!std::isfinite(speed) || speed < 0.0) {
    throw InputError("--speed = " + format_number(speed) + " rad/s: must be finite and ≥ 0");
  }
  Linearization result;
  result.speed = speed;
  const std::unique_ptr<DynamicsWorkspace> workspace = plant.make_workspace();
  plant.trim(speed, 0.0, /*hold_height=*/true, result.trim, *workspace);
  const int n = plant.num_beam_coordinates();
  const int nx = plant.num_states();
  result.state = Eigen::VectorXd::Zero(nx);
  result.state[state_index::kAngularVelocity] = speed;
  for (int k = 0; k < n; ++k)
    result.state[state_index::beam_coordinate(k)] = result.trim.beam_coordinates[k];
  result.input.resize(input_index::kCount);
  result.input << result.trim.force, result.trim.torque;
  result.A.resize(nx, nx);
  plant.state_jacobian(result.state, result.input, result.A, *workspace);
  result.B.resize(nx, input_index::kCount);
  plant.input_matrix(result.state, result.B, *workspace);
  result.open_loop = linear_modes(plant, result.A, speed);

  if (control != nullptr && control->mode == ControlMode::sdre) {
    ControlOptions options = *control;
    options.omega_ref = speed;
    options.ramp_time = 0.0;
    options.rate_hz = 0.0;
    options.torque_limit = 0.0;
    options.riccati = RiccatiUpdate::direct;
    options.export_riccati_at.clear();
    SdreController sdre(options, plant, nullptr, result.state);
    Eigen::VectorXd input(input_index::kCount);
    sdre.update(0.0, result.state, input);  // RunError if no stabilizing solution
    const Eigen::MatrixXd& K = sdre.last_riccati().K;
    result.gain = Eigen::MatrixXd::Zero(input_index::kCount, nx);
    for (std::size_t j = 0; j < sdre.input_columns().size(); ++j) {
      for (std::size_t i = 0; i < sdre.state_indices().size(); ++i) {
        result.gain(sdre.input_columns()[j], sdre.state_indices()[i]) =
            K(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
      }
    }
    result.closed_loop = linear_modes(plant, result.A - result.B * result.gain, speed);
  }
  return result;
}

}  // namespace rotorbeam
