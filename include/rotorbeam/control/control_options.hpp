#pragma once
// What the user chooses about control ([control] in the configuration). Open loop applies
// constant inputs; "sdre" is the state-dependent Riccati controller of docs/model.md §10,
// "pd" the PD law on the hub angle of (D75).
// Each closed choice is an enum; to_string gives its name in configurations, messages and
// files (config/ parses the names).

#include <array>
#include <optional>
#include <vector>

#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

/// control.mode: constant inputs, the SDRE controller, or the PD law.
enum class ControlMode { open_loop, sdre, pd };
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
                                          ControlMode::pd};
inline constexpr std::array kControlInputs{ControlInputs::torque, ControlInputs::force_and_torque};
inline constexpr std::array kBeamWeightings{BeamWeighting::per_coordinate, BeamWeighting::integral};
inline constexpr std::array kSdcMethods{SdcMethod::secant, SdcMethod::jacobian};
inline constexpr std::array kRiccatiUpdates{RiccatiUpdate::newton, RiccatiUpdate::direct};

/// "open-loop" | "sdre" | "pd".
constexpr const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::open_loop:
      return "open-loop";
    case ControlMode::sdre:
      return "sdre";
    case ControlMode::pd:
      return "pd";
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

  double rate_hz = 0.0;       ///< control updates per second; 0 = every step [Hz]
  double torque_limit = 0.0;  ///< |T| saturation [N·m]; 0 = none
  RiccatiUpdate riccati = RiccatiUpdate::newton;
  ControllerModelOptions model;
  std::vector<double> export_riccati_at;  ///< times at which to write the Riccati problem [s]

  void validate() const;  ///< InputError naming the key
};

}  // namespace rotorbeam
