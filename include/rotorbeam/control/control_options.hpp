#pragma once
// What the user chooses about control ([control] in the configuration). Open loop applies
// constant inputs; "sdre" is the state-dependent Riccati controller of docs/model.md §10,
// "pd" the PD law on the hub angle of (D75), "lqr-scheduled" LQR gains designed at the trims of
// a speed grid and interpolated (D95)–(D96), "finite-horizon" the gain of the Riccati
// differential equation on the SDRE's pair (D97)–(D98).
// Each closed choice is an enum; to_string gives its name in configurations, messages and
// files (config/ parses the names).

#include <array>
#include <optional>
#include <vector>

#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

/// control.mode: constant inputs, the SDRE controller, the PD law, the gain-scheduled LQR, or
/// the finite-horizon controller.
enum class ControlMode { open_loop, sdre, pd, lqr_scheduled, finite_horizon };
/// control.inputs: the SDRE controller acts on T alone, or on [F, T] (paper eq. 39).
enum class ControlInputs { torque, force_and_torque };
/// control.beam_weighting: Q on each beam coordinate (the paper's), or on (1/L)∫v² and (1/L)∫v̇².
enum class BeamWeighting { per_coordinate, integral };
/// control.sdc: the state-dependent coefficient A(z), secant (3-point Gauss–Legendre) or the
/// pointwise Jacobian.
enum class SdcMethod { secant, jacobian };
/// control.riccati: warm Newton–Kleinman updates from the previous solution, or a direct
/// solve at every update.
enum class RiccatiUpdate { newton, direct };

/// Every value of each choice, in the order messages list them.
inline constexpr std::array kControlModes{ControlMode::open_loop, ControlMode::sdre,
                                          ControlMode::pd, ControlMode::lqr_scheduled,
                                          ControlMode::finite_horizon};
inline constexpr std::array kControlInputs{ControlInputs::torque, ControlInputs::force_and_torque};
inline constexpr std::array kBeamWeightings{BeamWeighting::per_coordinate, BeamWeighting::integral};
inline constexpr std::array kSdcMethods{SdcMethod::secant, SdcMethod::jacobian};
inline constexpr std::array kRiccatiUpdates{RiccatiUpdate::newton, RiccatiUpdate::direct};

/// "open-loop" | "sdre" | "pd" | "lqr-scheduled" | "finite-horizon".
constexpr const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::open_loop:
      return "open-loop";
    case ControlMode::sdre:
      return "sdre";
    case ControlMode::pd:
      return "pd";
    case ControlMode::lqr_scheduled:
      return "lqr-scheduled";
    case ControlMode::finite_horizon:
      return "finite-horizon";
  }
  return "?";
}

/// "torque" | "force+torque".
constexpr const char* to_string(ControlInputs inputs) {
  switch (inputs) {
    case ControlInputs::torque:
      return "torque";
    case ControlInputs::force_and_torque:
      return "force+torque";
  }
  return "?";
}

/// "per-coordinate" | "integral".
constexpr const char* to_string(BeamWeighting weighting) {
  switch (weighting) {
    case BeamWeighting::per_coordinate:
      return "per-coordinate";
    case BeamWeighting::integral:
      return "integral";
  }
  return "?";
}

/// "secant" | "jacobian".
constexpr const char* to_string(SdcMethod sdc) {
  switch (sdc) {
    case SdcMethod::secant:
      return "secant";
    case SdcMethod::jacobian:
      return "jacobian";
  }
  return "?";
}

/// "newton" | "direct".
constexpr const char* to_string(RiccatiUpdate update) {
  switch (update) {
    case RiccatiUpdate::newton:
      return "newton";
    case RiccatiUpdate::direct:
      return "direct";
  }
  return "?";
}

/// The discretization the SDRE controller designs on; unset/0 fields mean "the plant's".
struct ControllerModelOptions {
  std::optional<DiscretizationMethod> method;  ///< unset: the plant's
  int nodes = 0;                               ///< FD nodes of the controller model [-]
  int modes = 0;                               ///< assumed modes of the controller model [-]
};

struct ControlOptions {
  ControlMode mode = ControlMode::open_loop;

  // Open loop.
  double torque = 0.0;  ///< constant hub torque T [N·m]
  double force = 0.0;   ///< constant vertical hub force F [N]

  // SDRE (docs/model.md §10) and PD (D75).
  double omega_ref = 80.0;  ///< reference spin rate ω_d [rad/s]
  double ramp_time = 0.0;   ///< ω_d ramps linearly from θ̇(0) over this time [s]; 0 = step
  ControlInputs inputs = ControlInputs::torque;
  // A climb-rate step of the reference (force+torque only, D99): ḣ_d = climb_rate_ref on
  // [climb_start, climb_end), 0 before and after (hover at the height reached); h_d = h(0) + ∫ḣ_d.
  double climb_rate_ref = 0.0;  ///< ḣ_d during the step [m/s]; 0 = hover throughout
  double climb_start = 0.0;     ///< when the step starts [s]
  double climb_end = 0.0;       ///< when it ends, back to hover [s]; 0 = never
  // Weights (paper eq. 40–41: Q = 1000·diag(100, 1000, 5, 25000 …), R = 200).
  double q_angle = 1e5;              ///< on ξ = ∫(θ̇ − ω_d) dt [1/rad²]
  double q_speed = 1e6;              ///< on θ̇ − ω_d [s²/rad²]
  double q_deflection = 5e3;         ///< on each beam coordinate (or ∫v²/L) [1/m²]
  double q_deflection_rate = 2.5e7;  ///< on each beam velocity (or ∫v̇²/L) [s²/m²]
  double q_height = 1e5;             ///< on h − h(0), force+torque only [1/m²]
  double q_climb_rate = 2.5e4;       ///< on ḣ, force+torque only [s²/m²]
  double r_torque = 200.0;           ///< R on T [1/(N·m)²]
  double r_force = 200.0;            ///< R on F [1/N²]
  BeamWeighting beam_weighting = BeamWeighting::per_coordinate;
  SdcMethod sdc = SdcMethod::secant;
  // PD (D75): T = k_p (θ(0) + ω_d t − θ) + k_d (ω_d − θ̇).
  double pd_kp = 4000.0;  ///< k_p, on the hub angle error [N·m/rad]
  double pd_kd = 150.0;   ///< k_d, on the spin rate error [N·m·s/rad]

  // Gain-scheduled LQR (D95)–(D96): the trims of this grid of spin rates [rad/s], increasing.
  std::vector<double> schedule_speeds;
  // Finite horizon (D97)–(D98): receding (horizon > 0) or fixed time (final_time > 0).
  double horizon = 0.0;        ///< receding horizon T [s]; 0 = none
  double final_time = 0.0;     ///< end t_f of a fixed-time manoeuvre [s]; 0 = none
  double q_final_scale = 1.0;  ///< terminal weight Q_f = q_final_scale · Q [-]

  double rate_hz = 0.0;       ///< control updates per second; 0 = every step [Hz]
  double torque_limit = 0.0;  ///< |T| saturation [N·m]; 0 = none
  RiccatiUpdate riccati = RiccatiUpdate::newton;
  ControllerModelOptions model;
  std::vector<double> export_riccati_at;  ///< times at which to write the Riccati problem [s]

  /// Whether the mode designs on the SDRE's machinery (trim, z, A(z), B(x), Q, R).
  bool model_based() const {
    return mode == ControlMode::sdre || mode == ControlMode::lqr_scheduled ||
           mode == ControlMode::finite_horizon;
  }
  void validate() const;  ///< InputError naming the key
  /// ḣ_d(t) [m/s] and h_d(t) − h(0) [m] of the climb step (0 without one).
  double climb_rate_reference(double time) const;
  double height_reference_offset(double time) const;
  /// The checks that need θ̇(0) [rad/s]: a speed grid that covers the reference ω_d(t).
  void validate_reference(double initial_speed) const;
};

}  // namespace rotorbeam
