#pragma once
// Uniform induced velocity of a rotor disc from momentum theory (docs/model.md (D67), "Induced
// velocity"), with an empirical curve in the vortex-ring state, and the coupled problem in
// which the thrust itself depends on the induced velocity.
//
// Conventions: thrust T [N] positive upwards (the rotor pushes air down), climb speed V_c
// [m/s] positive upwards, induced velocity v_i [m/s] positive downwards through the disc.
// With the disc loading w = T/(2ρA) [m²/s²] and the hover induced velocity v_h = √w:
//
//   climb and hover, V_c ≥ 0:       v_i = −V_c/2 + √((V_c/2)² + v_h²)      (v_i² + V_c v_i = w)
//   windmill state, V_c < −2 v_h:   v_i = −V_c/2 − √((V_c/2)² − v_h²)      (v_i² + V_c v_i = −w)
//   vortex-ring state, −2 v_h ≤ V_c < 0, x = V_c/v_h ∈ [−2, 0):
//       v_i/v_h = P(x)/κ + c x,  P(x) = κ + k1 x + k2 x² + k3 x³ + k4 x⁴,
//       κ = 1.15, k1 = −1.125, k2 = −1.372, k3 = −1.718, k4 = −0.655,
//       c = (P(−2)/κ − 1)/2 = 0.0113043...
//
// P is the empirical fit to measured inflow in the vortex-ring state of Leishman, Principles
// of Helicopter Aerodynamics, 2nd ed. (Cambridge 2006), §2.14 (the coefficients as given in
// the project brief; they agree with an independent public implementation, but the book's
// text was not available to check). κ is the hover induced-power factor of the real rotors
// behind the fit, so P(0) = κ, not 1. The momentum branches here are ideal (κ = 1), so the
// fit is used relative to hover, P(x)/κ: that joins the climb branch exactly at x = 0 (value
// 1). At x = −2 it gives P(−2)/κ = 1.0226 against the windmill branch's 1; the linear term
// c x removes that 2.3 % mismatch while leaving x = 0 untouched. The curve is therefore
// continuous everywhere (tests: rotor_aero_test), but not smooth: its slope jumps at x = 0
// (−1/2 on the climb side, −0.967 inside) and the windmill branch's slope is infinite at
// x = −2 (a square-root singularity of momentum theory itself). Inside the vortex ring the
// curve lies between 1 and 1.93 v_h, and ∂v_i/∂T > 0 everywhere.
//
// Negative thrust (pushing air upwards) uses the mirror symmetry of the flow under z → −z:
// v_i(−T, V_c) = −v_i(T, −V_c). T = 0 gives v_i = 0 for every V_c. No input with finite
// values gives a NaN; the only infinite output is ∂v_i/∂T at T = 0 in hover (v_i ∝ √T).

#include <functional>

namespace rotorbeam {

/// Which part of the curve applies, for the state with the thrust pointing up (after the
/// mirror of a negative thrust).
enum class InflowBranch {
  climb,        ///< V_c ≥ 0 (hover included): momentum theory
  vortex_ring,  ///< −2 v_h ≤ V_c < 0: the empirical curve
  windmill,     ///< V_c < −2 v_h: the other momentum branch
};

/// The induced velocity and its partial derivatives at one (T, V_c).
struct MomentumInflow {
  double induced_velocity = 0.0;  ///< v_i [m/s], down positive
  double by_thrust = 0.0;         ///< ∂v_i/∂T [m/(N·s)]; +∞ at T = 0, V_c = 0
  double by_climb_speed = 0.0;    ///< ∂v_i/∂V_c [-]
  InflowBranch branch = InflowBranch::climb;
  bool mirrored = false;  ///< T < 0: evaluated as −v_i(−T, −V_c); `branch` is that of (−T, −V_c)
};

/// v_h = √(T/(2ρA)) [m/s] for T ≥ 0, and −√(−T/(2ρA)) for T < 0 (the mirrored rotor).
/// thrust T [N], air_density ρ [kg/m³] > 0, disc_area A [m²] > 0; InputError otherwise.
double hover_induced_velocity(double thrust, double air_density, double disc_area);

/// v_i and its derivatives for thrust T [N], climb speed V_c [m/s], ρ [kg/m³] > 0 and
/// A [m²] > 0 (see the file comment for the curve). InputError for non-finite input or
/// ρ, A ≤ 0; RunError if T/(2ρA) overflows.
MomentumInflow momentum_inflow(double thrust, double climb_speed, double air_density,
                               double disc_area);

/// The same curve for the disc loading w = T/(2ρA) [m²/s²] given directly, without input
/// checks (the BEMT annulus' residual, whose ρ and area are checked once per solve): w and
/// V_c [m/s] must be finite. `by_thrust` is then ∂v_i/∂w [s/m].
MomentumInflow momentum_inflow_of_loading(double loading, double climb_speed);

/// Momentum theory's ideal power P = T (V_c + v_i) [W] (climb power T V_c plus induced
/// power T v_i) for T [N], V_c [m/s], ρ [kg/m³], A [m²].
double ideal_power(double thrust, double climb_speed, double air_density, double disc_area);

struct CoupledInflowOptions {
  double tolerance = 1e-12;   ///< absolute tolerance on v_i [m/s] (> 0)
  int max_evaluations = 500;  ///< of the thrust function, bracket search included
};

struct CoupledInflowSolution {
  double induced_velocity = 0.0;  ///< v_i [m/s] with v_i = inflow(T(v_i), V_c)
  double thrust = 0.0;            ///< T(v_i) [N]
  MomentumInflow inflow;          ///< the momentum relation at the solution, with its derivatives
  double residual = 0.0;          ///< v_i − inflow(T(v_i), V_c) [m/s]
  int evaluations = 0;            ///< calls of the thrust function
};

/// Solves v_i = inflow(T(v_i), V_c) for a thrust T(v_i) [N] that depends on the induced
/// velocity v_i [m/s] (e.g. blade-element thrust, which falls as the inflow grows), by
/// Brent's method on g(v) = v − inflow(T(v), V_c) after bracketing the root.
///
/// Convergence is guaranteed for a continuous T with |T(v)| growing slower than v² (e.g.
/// bounded or affine in v, as blade-element thrust is): |inflow(T, V_c)| ≤ 1.94 √(|T|/(2ρA))
/// for every V_c, so g(v) → ±∞ as v → ±∞ and the bracket search from g(0) = −inflow(T(0))
/// (doubling away from 0) finds a sign change. RunError if T returns a non-finite value or
/// no sign change is found within the budget (T growing as fast as v² or faster); InputError
/// for bad ρ [kg/m³], A [m²], V_c [m/s] or options.
CoupledInflowSolution solve_coupled_inflow(const std::function<double(double)>& thrust_of_inflow,
                                           double climb_speed, double air_density, double disc_area,
                                           const CoupledInflowOptions& options = {});

/// Implicit differentiation of v_i = inflow(T(v_i, p), V_c(p)) with respect to a parameter p:
///   dv_i/dp = (∂v_i/∂T ∂T/∂p + ∂v_i/∂V_c ∂V_c/∂p) / (1 − ∂v_i/∂T ∂T/∂v_i).
/// `at_solution` is CoupledInflowSolution::inflow; thrust_by_inflow ∂T/∂v_i [N·s/m],
/// thrust_by_parameter ∂T/∂p [N/unit of p], climb_speed_by_parameter ∂V_c/∂p [m/s per unit
/// of p]. Returns dv_i/dp [m/s per unit of p]. RunError if the denominator vanishes (the
/// coupled solution is not locally unique) or the result is not finite.
double coupled_inflow_sensitivity(const MomentumInflow& at_solution, double thrust_by_inflow,
                                  double thrust_by_parameter, double climb_speed_by_parameter);

}  // namespace rotorbeam
