#pragma once
// Blade-element momentum theory for one annulus of a rotor in hover or axial flight
// (docs/model.md (D68)): the thrust of the blade elements at
// radius r_s balances the momentum flux through the annulus, with Prandtl's tip (and
// optionally root) loss factor F. There is no swirl (tangential induction): the induced
// velocity v_i is axial, as in docs/model.md (D67).
//
// One unknown, the inflow angle φ, and a bracketed root find, after Ning ("A simple solution
// method for the blade element momentum equations with guaranteed convergence", Wind Energy
// 17, 2014), adapted to a rotor. With W = U_t/cos φ, v_i(φ) = U_t tan φ − V_c (kinematics),
// α_e = θ − φ, C_n = C_L cos φ − C_D sin φ, the local solidity σ' = N_b c/(2π r_s), the blade
// elements' thrust per unit radius is dT/dr = N_b ½ρ c W² C_n and the momentum balance
//   dT/dr = 4π ρ F (V_c + v_i) v_i r_s
// reads v_i = inflow(w, V_c) with the annulus' loading w = (dT/dr)/(4πρF r_s) = W² σ' C_n/(4F)
// (momentum_inflow.hpp with the thrust per unit radius and the "area" 2π r_s F per unit
// radius). The residual, multiplied by cos φ so that it stays finite at φ = ±90°, is
//   G(φ) = U_t sin φ − V_c cos φ − inflow(w cos²φ, V_c cos φ),
//   w cos²φ = U_t² σ' C_n(φ)/(4F(φ))   (inflow is homogeneous: v(k²w, kV) = k v(w, V)).
// It divides by no speed, so hover (V_c = 0) needs no special case (Ning's wind-turbine
// residual divides by the axial speed). In the propeller state this is exactly the rotor
// BEMT equation above; where the element's thrust is negative (a fast climb at a small pitch,
// inboard) or V_c < 0 the same curve gives the windmill branch or the vortex-ring fit (their
// use per annulus is the usual BEMT extrapolation of a whole-rotor relation).
//
// Bracket: at φ_0 = atan2(V_c, U_t) (no induced velocity) G = −cos φ_0 inflow(...) has the
// sign of −C_n(φ_0); at φ = +90° G ≥ U_t > 0 and at −90° G ≤ −U_t < 0 whenever C_D ≥ 0 there.
// So the root lies in [φ_0, 90°] when the element lifts at φ_0 and in [−90°, φ_0] otherwise,
// and a safeguarded Newton iteration in that bracket (root_finding.hpp: Newton steps with the
// analytic ∂G/∂φ, Brent's method when a step leaves the bracket or does not halve |G|)
// converges for any continuous polar, from the caller's warm start or the small-angle closed
// form. A table polar
// with the error policy limits the bracket to the angles its rows cover. Where several roots
// exist (a polar with stall), the one in that bracket is returned.

#include <limits>

#include "rotorbeam/aero/inflow_start.hpp"
#include "rotorbeam/aero/polar.hpp"

namespace rotorbeam {

/// One annulus: geometry, speeds and air.
struct BemtSection {
  double radius = 0.0;        ///< r_s, distance of the annulus from the rotor axis [m] (> 0)
  double rotor_radius = 0.0;  ///< R = r + L, the tip's distance from the axis [m] (≥ r_s)
  int num_blades = 1;         ///< N_b [-] (≥ 1)
  double chord = 0.0;         ///< c [m] (> 0)
  double pitch = 0.0;  ///< θ, section pitch from the plane of rotation (root pitch + twist) [rad]
  double tangential_speed = 0.0;  ///< U_t, in the direction of rotation [m/s] (> 0)
  double climb_speed =
      0.0;  ///< V_c, axial speed of the section, up positive (U_p of docs/model.md (D3)) [m/s]
  double air_density = 0.0;  ///< ρ_f [kg/m³] (> 0)
};

struct BemtOptions {
  bool tip_loss = true;      ///< Prandtl's tip loss F_tip
  bool root_loss = false;    ///< Prandtl's root loss F_root (needs root_radius)
  double root_radius = 0.0;  ///< R_root, where the lifting blade starts [m] (0 < R_root < r_s)
  double angle_tolerance = 1e-14;  ///< absolute tolerance on φ [rad] (> 0)
  int max_evaluations = 500;       ///< of the residual
};

struct BemtSolution {
  double inflow_angle = 0.0;       ///< φ = atan2(V_c + v_i, U_t) [rad]
  double induced_velocity = 0.0;   ///< v_i [m/s], down positive
  double angle_of_attack = 0.0;    ///< α_e = θ − φ [rad]
  double lift_coefficient = 0.0;   ///< C_L(α_e) [-]
  double drag_coefficient = 0.0;   ///< C_D(α_e) [-]
  double loss_factor = 1.0;        ///< F = F_tip F_root at φ [-]
  double relative_speed = 0.0;     ///< W = √(U_t² + (V_c + v_i)²) [m/s]
  double thrust_per_length = 0.0;  ///< f_z = ℓ cos φ − d sin φ, along +e_z, per blade [N/m]
  double in_plane_force_per_length = 0.0;  ///< f_t = ℓ sin φ + d cos φ, along −e_t, per blade [N/m]
  int evaluations = 0;                     ///< residual evaluations
};

/// The residual G(φ) and its partial derivatives at one inflow angle (Newton's slope and the
/// implicit derivative of φ(U_t, V_c), docs/model.md (D72)).
struct BemtResidual {
  double value = 0.0;                ///< G [m/s]
  double by_angle = 0.0;             ///< ∂G/∂φ [m/s per rad]
  double by_tangential_speed = 0.0;  ///< ∂G/∂U_t [-]
  double by_climb_speed = 0.0;       ///< ∂G/∂V_c [-]
  double loss_factor = 1.0;          ///< F at φ [-]
};

struct BemtAngle {
  double inflow_angle = 0.0;  ///< φ [rad]
  int evaluations = 0;        ///< residual evaluations
  /// The residual and its partials at the last Newton iterate; `has_partials` when that is
  /// within angle_tolerance of φ (then the implicit derivative needs no further evaluation).
  BemtResidual partials;
  bool has_partials = false;
  /// sin φ, cos φ [-] and the polar at α_e = θ − φ from the last residual evaluation, carried
  /// to φ across the last Newton step δ (sin, cos to O(δ³), the coefficients to O(δ²)), so
  /// the loads need no evaluation of their own; `has_section_values` false when the solve
  /// ended without a Newton step (Brent's fallback, φ_0 exact).
  double sin_inflow_angle = 0.0;
  double cos_inflow_angle = 1.0;
  PolarCoefficients coefficients;
  bool has_section_values = false;
  bool fast = false;  ///< accepted by the predictor's one Newton step (the overload below)
};

/// Prandtl's tip loss F_tip = (2/π) arccos(exp(−(N_b/2)(R − r)/(r |sin φ|))) [-] for N_b
/// blades, radius r [m], rotor radius R [m] and the inflow angle's sine sin φ [-]. Evaluated
/// as (4/π) arcsin(√(−expm1(−f)/2)), which keeps its digits as F → 0 at the tip. 1 at φ = 0.
double prandtl_tip_loss(int num_blades, double radius, double rotor_radius,
                        double sin_inflow_angle);

/// Prandtl's root loss F_root = (2/π) arccos(exp(−(N_b/2)(r − R_root)/(R_root |sin φ|))) [-]
/// (the hub-loss form of Ning's CCBlade and of AeroDyn), radius r [m], root radius R_root [m].
double prandtl_root_loss(int num_blades, double radius, double root_radius,
                         double sin_inflow_angle);

/// The annulus residual G(φ) [m/s] of the file comment at inflow angle φ [rad] (no input
/// checks: for implicit differentiation at a solution of solve_bemt_section).
double bemt_residual(const BemtSection& section, const Polar& polar, const BemtOptions& options,
                     double inflow_angle);

/// G(φ) [m/s] and its partials ∂G/∂φ, ∂G/∂U_t, ∂G/∂V_c, analytic (no input checks).
BemtResidual bemt_residual_partials(const BemtSection& section, const Polar& polar,
                                    const BemtOptions& options, double inflow_angle);

/// The annulus' inflow angle φ [rad] alone (the time loop's solve), by the safeguarded Newton
/// iteration from `guess` [rad] (the previous evaluation's φ; NaN: the small-angle closed
/// form). The result does not depend on the guess beyond options.angle_tolerance. Input
/// checks and errors as solve_bemt_section.
BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options,
                                  double guess = std::numeric_limits<double>::quiet_NaN());

/// The time loop's solve, from the previous solve of this station (`start`, updated on
/// return; default-constructed: a cold start). With a smooth polar (Polar::smooth) it first
/// predicts φ ≈ φ' + (dφ/dU_t) ΔU_t + (dφ/dV_c) ΔV_c from the last answer φ' and its
/// sensitivities, takes one Newton step δ = −G/G_φ there and accepts it when the Newton error
/// bound K δ² with the curvature K = |G_φφ|/(2|G_φ|) (estimated from the last two slopes of G,
/// with a safety factor and a floor, bemt.cpp) is below options.angle_tolerance; otherwise the
/// safeguarded bracketed iteration from the prediction, as the overload above. Either way φ is
/// the root to the tolerance, whatever the history.
BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options, InflowStart& start);

/// Where the fast path's Newton iteration stands after its first step, taken elsewhere (the
/// time loop's solve of many stations at once, src/aero/bemt_batch.cpp, hands over the
/// stations whose first step it does not accept).
struct BemtNewtonState {
  double angle = 0.0;       ///< the next iterate x₁ = x₀ + δ₀ [rad]
  double last_angle = 0.0;  ///< x₀, where the residual was evaluated [rad]
  double last_slope = 0.0;  ///< ∂G/∂φ at x₀ [m/s per rad]
  double curvature = std::numeric_limits<double>::quiet_NaN();  ///< the estimate so far [1/rad]
  double last_step = 0.0;                                       ///< |δ₀| [rad]
};

/// The time loop's solve continued from `state` with the second Newton step: the same answer
/// as the overload above from `start` (which `state` came from), to the tolerance, without
/// evaluating the residual at x₀ again. `start` is updated as there.
BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options, InflowStart& start,
                                  const BemtNewtonState& state);

/// Solves the annulus for φ and returns the inflow, the coefficients and the section loads
/// per unit length of one blade (docs/model.md (D66)). InputError for invalid input, among them a
/// station at the tip with tip loss on (F = 0 there: f_z → 0 in the limit, like √(R − r_s),
/// but f_t keeps the profile drag) or at or inside the root radius with root loss on; U_t
/// must be > 0 (for a rotor at rest the blade-element model does not apply). RunError if the
/// polar refuses an angle or no balance exists within the polar's angle range.
BemtSolution solve_bemt_section(const BemtSection& section, const Polar& polar,
                                const BemtOptions& options = {});

}  // namespace rotorbeam
