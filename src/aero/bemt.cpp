#include "rotorbeam/aero/bemt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "aero/bemt_acceptance.hpp"
#include "common/format.hpp"
#include "rotorbeam/aero/momentum_inflow.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

using bemt_acceptance::curvature_between;
using bemt_acceptance::kCurvatureFloor;
using bemt_acceptance::kCurvatureSafety;
using bemt_acceptance::kFastSteps;

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// (2/π) arccos(e^{−f}) = (4/π) arcsin(√((1 − e^{−f})/2)), accurate for small f, and its
// slope dF/df = (2/π) e^{−f}/√(1 − e^{−2f}) (with 1 − e^{−2f} = m (2 − m), m = 1 − e^{−f}).
// Beyond f = 40, 1 − F < 3·10⁻¹⁸ rounds to 1: no transcendental call there.
struct PrandtlFactor {
  double value;     // F [-]
  double by_angle;  // dF/dφ [1/rad]
};
PrandtlFactor prandtl_factor(double exponent, double cot_phi) {
  if (!(exponent <= 40.0)) return {1.0, 0.0};
  double value, by_exponent;
  if (exponent < 0.5) {
    // Near the tip e^{−f} → 1, where arccos loses digits: the arcsin form.
    const double m = -std::expm1(-exponent);
    value = (4.0 / std::numbers::pi) * std::asin(std::sqrt(0.5 * m));
    by_exponent = (2.0 / std::numbers::pi) * (1.0 - m) / std::sqrt(m * (2.0 - m));
  } else {
    const double e = std::exp(-exponent);  // ≤ 0.61: arccos well conditioned
    value = (2.0 / std::numbers::pi) * std::acos(e);
    by_exponent = (2.0 / std::numbers::pi) * e / std::sqrt((1.0 - e) * (1.0 + e));
  }
  // f = K/|sin φ| ⇒ df/dφ = −f cot φ.
  return {value, by_exponent * (-exponent * cot_phi)};
}
double prandtl_factor(double exponent) { return prandtl_factor(exponent, 0.0).value; }

[[noreturn]] void fail(const std::string& message) { throw InputError("BEMT: " + message); }

// Builds no message unless something is wrong (this runs once per station and time step).
[[gnu::cold, gnu::noinline]] void validate_in_detail(const BemtSection& s,
                                                     const BemtOptions& options);
void validate(const BemtSection& s, const BemtOptions& options) {
  // All checks of validate_in_detail in one expression without branches (NaN fails every
  // comparison); the detail, and the message, only when one fails.
  const bool fine = (s.radius > 0.0) & (s.radius <= s.rotor_radius) & (s.rotor_radius < kInfinity) &
                    (s.num_blades >= 1) & (s.chord > 0.0) & (s.chord < kInfinity) &
                    (std::abs(s.pitch) < kInfinity) & (s.tangential_speed > 0.0) &
                    (s.tangential_speed < kInfinity) & (std::abs(s.climb_speed) < kInfinity) &
                    (s.air_density > 0.0) & (s.air_density < kInfinity) &
                    (options.angle_tolerance > 0.0) & (options.angle_tolerance < kInfinity) &
                    (options.max_evaluations >= 1) &
                    (!options.tip_loss | (s.radius < s.rotor_radius)) & !options.root_loss;
  if (!fine) validate_in_detail(s, options);
}
void validate_in_detail(const BemtSection& s, const BemtOptions& options) {
  const auto finite_positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!finite_positive(s.radius))
    fail("radius r_s = " + format_precise(s.radius) + " m must be > 0");
  if (!finite_positive(s.rotor_radius)) {
    fail("rotor radius R = " + format_precise(s.rotor_radius) + " m must be > 0");
  }
  if (!(s.radius <= s.rotor_radius)) {
    fail("radius r_s = " + format_precise(s.radius) +
         " m lies beyond the rotor radius R = " + format_precise(s.rotor_radius) + " m");
  }
  if (s.num_blades < 1)
    fail("number of blades N_b = " + std::to_string(s.num_blades) + " must be >= 1");
  if (!finite_positive(s.chord)) fail("chord c = " + format_precise(s.chord) + " m must be > 0");
  if (!std::isfinite(s.pitch)) fail("pitch theta must be finite");
  if (!finite_positive(s.tangential_speed)) {
    fail("tangential speed U_t = " + format_precise(s.tangential_speed) +
         " m/s must be > 0 (the blade-element model needs a turning rotor)");
  }
  if (!std::isfinite(s.climb_speed)) fail("climb speed V_c must be finite");
  if (!finite_positive(s.air_density)) {
    fail("air density = " + format_precise(s.air_density) + " kg/m^3 must be > 0");
  }
  if (!finite_positive(options.angle_tolerance)) {
    fail("angle tolerance = " + format_precise(options.angle_tolerance) + " rad must be > 0");
  }
  if (options.max_evaluations < 1) fail("max_evaluations must be >= 1");
  // F_tip is smallest at |sin φ| = 1; zero there means zero everywhere near φ = ±90°.
  // F(sin φ = 1) > 0 exactly when its exponent is (prandtl_factor), without the asin.
  // (With r_s > 0 and N_b ≥ 1 normal numbers, (N_b/2)(R − r_s)/r_s > 0 exactly when R > r_s:
  // R − r_s ≥ ulp(r_s)/2 cannot underflow to 0 in the quotient.)
  if (options.tip_loss && !(s.radius < s.rotor_radius)) {
    fail("station r_s = " + format_precise(s.radius) +
         " m is at the tip (R = " + format_precise(s.rotor_radius) +
         " m), where the tip-loss factor F = 0 (the thrust vanishes there in the limit, the "
         "in-plane drag load does not); solve just inside the tip or switch tip loss off");
  }
  if (options.root_loss) {
    if (!finite_positive(options.root_radius)) {
      fail("root radius = " + format_precise(options.root_radius) +
           " m must be > 0 for the root loss");
    }
    if (!(s.radius > options.root_radius &&
          0.5 * s.num_blades * (s.radius - options.root_radius) / options.root_radius > 0.0)) {
      fail("station r_s = " + format_precise(s.radius) + " m is at or inside the root radius " +
           format_precise(options.root_radius) + " m, where the root-loss factor F = 0");
    }
  }
}

// One residual evaluation and what the loads need from it (sin φ, cos φ, the polar at θ − φ).
struct Evaluation {
  BemtResidual residual;
  double sin_phi = 0.0;
  double cos_phi = 1.0;
  PolarCoefficients coefficients;
};

// The annulus residual G(φ) of bemt.hpp and its partial derivatives, at one inflow angle.
class AnnulusResidual {
 public:
  AnnulusResidual(const BemtSection& section, const Polar& polar, const BemtOptions& options)
      : s_(section),
        polar_(polar),
        options_(options),
        // ∂((dT/dr) cos²φ)/∂U_t = 2 N_b ½ρ c U_t C_n [N·s/m²] per unit C_n
        thrust_per_normal_by_speed_(section.num_blades * section.air_density * section.chord *
                                    section.tangential_speed),
        // (dT/dr) cos²φ = N_b ½ρ c U_t² C_n [N/m] per unit C_n
        thrust_per_normal_coefficient_(0.5 * thrust_per_normal_by_speed_ *
                                       section.tangential_speed),
        inverse_density_radius_(1.0 / (section.air_density * section.radius)),
        // the momentum "loading" per unit thrust without F: 1/(2ρ · 2π r_s) [m/kg]
        loading_per_thrust_((0.25 / std::numbers::pi) * inverse_density_radius_),
        tip_exponent_(0.5 * section.num_blades * (section.rotor_radius - section.radius) *
                      section.air_density * inverse_density_radius_),
        root_exponent_(options.root_loss
                           ? 0.5 * section.num_blades * (section.radius - options.root_radius) /
                                 options.root_radius
                           : 0.0) {}

  // F = F_tip F_root and dF/dφ at sin φ, cos φ (once per residual: the asin and expm1 are the
  // dearest part of it).
  PrandtlFactor loss_factor(double sin_phi, double cos_phi) const {
    PrandtlFactor factor{1.0, 0.0};
    const double inverse_sin = 1.0 / sin_phi;
    const double inverse_abs_sin = std::abs(inverse_sin);
    const double cot = cos_phi * inverse_sin;
    if (options_.tip_loss) factor = prandtl_factor(tip_exponent_ * inverse_abs_sin, cot);
    if (options_.root_loss) {
      const PrandtlFactor root = prandtl_factor(root_exponent_ * inverse_abs_sin, cot);
      factor = {factor.value * root.value,
                factor.by_angle * root.value + factor.value * root.by_angle};
    }
    return factor;
  }

  Evaluation evaluate(double phi) const {
    Evaluation e;
    evaluate(phi, e.residual, e.sin_phi, e.cos_phi, e.coefficients);
    return e;
  }
  // The same into the caller's fields (the fast path writes its answer in place: copying a
  // struct just written field by field costs store-forwarding stalls).
  void evaluate(double phi, BemtResidual& r, double& sin_out, double& cos_out,
                PolarCoefficients& c) const {
    const double sin_phi = sin_out = std::sin(phi);
    const double cos_phi = cos_out = std::cos(phi);
    c = polar_.coefficients(s_.pitch - phi);
    const PrandtlFactor factor = loss_factor(sin_phi, cos_phi);
    const double normal = c.lift * cos_phi - c.drag * sin_phi;  // C_n
    // dC_n/dφ with dα_e/dφ = −1
    const double normal_by_angle =
        -c.lift_slope * cos_phi - c.lift * sin_phi + c.drag_slope * sin_phi - c.drag * cos_phi;
    // The annulus' momentum relation is the disc's with the thrust per unit radius dT/dr and
    // the area per unit radius 2π r_s F; both thrust and climb speed scaled by cos φ (cos²φ
    // on the loading) so that W² = U_t²/cos²φ never appears. ρ, r_s > 0 and F > 0 inside the
    // tip (validate), so the loading needs none of momentum_inflow's input checks.
    const double scaled_thrust = thrust_per_normal_coefficient_ * normal;  // (dT/dr) cos²φ [N/m]
    const double inverse_factor = 1.0 / factor.value;
    const double loading_per_thrust = loading_per_thrust_ * inverse_factor;  // 1/(2ρ 2π r_s F)
    MomentumInflow m = momentum_inflow_of_loading(scaled_thrust * loading_per_thrust,
                                                  s_.climb_speed * cos_phi);  // v_i cos φ [m/s]
    m.by_thrust *= loading_per_thrust;
    r.loss_factor = factor.value;
    r.value = s_.tangential_speed * sin_phi - s_.climb_speed * cos_phi - m.induced_velocity;
    // ∂v/∂A = −(∂v/∂T) T/A for the loading T/(2ρA), and ∂A/∂φ / A = F'/F.
    const double thrust_by_angle =
        thrust_per_normal_coefficient_ * normal_by_angle -
        (factor.by_angle != 0.0 ? scaled_thrust * factor.by_angle * inverse_factor : 0.0);
    r.by_angle = s_.tangential_speed * cos_phi + s_.climb_speed * sin_phi -
                 (m.by_thrust * thrust_by_angle - m.by_climb_speed * s_.climb_speed * sin_phi);
    r.by_tangential_speed = sin_phi - m.by_thrust * thrust_per_normal_by_speed_ * normal;
    r.by_climb_speed = -cos_phi * (1.0 + m.by_climb_speed);
  }

  BemtResidual at(double phi) const { return evaluate(phi).residual; }
  double operator()(double phi) const { return at(phi).value; }

 private:
  const BemtSection& s_;
  const Polar& polar_;
  const BemtOptions& options_;
  double thrust_per_normal_by_speed_;
  double thrust_per_normal_coefficient_;
  double inverse_density_radius_;  ///< 1/(ρ r_s) [m²/kg]
  double loading_per_thrust_;      ///< 1/(2ρ · 2π r_s) [m/kg]
  double tip_exponent_;            ///< (N_b/2)(R − r_s)/r_s [-]
  double root_exponent_;           ///< (N_b/2)(r_s − R_root)/R_root [-]
};

// The answer of a solve whose last evaluation was at x and whose root is x + step: that
// evaluation's sin, cos and coefficients (in `angle`) carried across the step.
void carry_section_values(double step, BemtAngle& angle) {
  const double half_square = 0.5 * step * step;
  const double sin_phi = angle.sin_inflow_angle, cos_phi = angle.cos_inflow_angle;
  angle.sin_inflow_angle = sin_phi * (1.0 - half_square) + cos_phi * step;
  angle.cos_inflow_angle = cos_phi * (1.0 - half_square) - sin_phi * step;
  PolarCoefficients& c = angle.coefficients;  // α_e = θ − φ moves by −step
  c.lift -= c.lift_slope * step;
  c.drag -= c.drag_slope * step;
  angle.has_section_values = true;
}

// Records a solve in the station's start: the answer, its speeds, its sensitivities from the
// last evaluation's partials, that evaluation's slope and the curvature.
void remember(const BemtSection& section, double phi, const BemtResidual* last, double last_angle,
              double curvature, InflowStart& start) {
  start.inflow_angle = phi;
  start.tangential_speed = section.tangential_speed;
  start.climb_speed = section.climb_speed;
  const double slope = last ? last->by_angle : 0.0;
  if (last && std::isfinite(slope) && slope != 0.0) {
    const double inverse_slope = 1.0 / slope;
    start.angle_by_tangential_speed = -last->by_tangential_speed * inverse_slope;
    start.angle_by_climb_speed = -last->by_climb_speed * inverse_slope;
    start.slope_angle = last_angle;
    start.slope = slope;
  } else {
    start.angle_by_tangential_speed = start.angle_by_climb_speed = 0.0;
    start.slope_angle = start.slope = std::numeric_limits<double>::quiet_NaN();
  }
  if (std::isfinite(curvature)) start.curvature = curvature;
}

// The bracketed safeguarded Newton solve from `guess` (NaN: the closed form), after validate.
BemtAngle solve_bracketed(const BemtSection& section, const Polar& polar,
                          const BemtOptions& options, double guess, InflowStart* start);

}  // namespace

double prandtl_tip_loss(int num_blades, double radius, double rotor_radius,
                        double sin_inflow_angle) {
  if (!(radius < rotor_radius)) return 0.0;
  const double exponent =
      0.5 * num_blades * (rotor_radius - radius) / (radius * std::abs(sin_inflow_angle));
  return prandtl_factor(exponent);
}

double prandtl_root_loss(int num_blades, double radius, double root_radius,
                         double sin_inflow_angle) {
  if (!(radius > root_radius)) return 0.0;
  const double exponent =
      0.5 * num_blades * (radius - root_radius) / (root_radius * std::abs(sin_inflow_angle));
  return prandtl_factor(exponent);
}

double bemt_residual(const BemtSection& section, const Polar& polar, const BemtOptions& options,
                     double inflow_angle) {
  return AnnulusResidual(section, polar, options)(inflow_angle);
}

BemtResidual bemt_residual_partials(const BemtSection& section, const Polar& polar,
                                    const BemtOptions& options, double inflow_angle) {
  return AnnulusResidual(section, polar, options).at(inflow_angle);
}

namespace {

// The fast path's Newton steps (bemt.hpp) from `state` (the iterate x, the previous slope and
// the curvature so far), each accepted by the error bound; the curvature is the largest
// estimate seen (the stored one, then each pair of slopes along the way). A second step, whose
// start is within K δ₁² of the root, is nearly always accepted (the station at the tip, with
// K ≈ 10⁴/rad). A step that does not halve goes to the bracketed solve.
BemtAngle fast_newton(const BemtSection& section, const Polar& polar, const BemtOptions& options,
                      InflowStart& start, const BemtNewtonState& state, int first_evaluation) {
  const AnnulusResidual residual(section, polar, options);
  const double tolerance = options.angle_tolerance;
  BemtAngle angle;
  double x = state.angle, last_angle = state.last_angle, last_slope = state.last_slope;
  double curvature = state.curvature, previous_step = state.last_step;
  for (int evaluations = first_evaluation; evaluations <= kFastSteps; ++evaluations) {
    residual.evaluate(x, angle.partials, angle.sin_inflow_angle, angle.cos_inflow_angle,
                      angle.coefficients);
    const double slope = angle.partials.by_angle;
    const double step = -angle.partials.value / slope;
    const double estimate = curvature_between(last_angle, last_slope, x, slope);
    if (std::isfinite(estimate)) {
      curvature = std::isfinite(curvature) ? std::max(curvature, estimate) : estimate;
    }
    if (!std::isfinite(step) || std::abs(step) > 0.5 * previous_step) break;
    const double bound = std::max(std::isfinite(curvature) ? curvature : 0.0, kCurvatureFloor);
    if (std::abs(step) <= tolerance ||
        (std::isfinite(curvature) && kCurvatureSafety * bound * step * step <= tolerance)) {
      angle.inflow_angle = x + step;
      angle.evaluations = evaluations;
      angle.has_partials = std::abs(step) <= tolerance;
      angle.fast = true;
      carry_section_values(step, angle);
      remember(section, angle.inflow_angle, &angle.partials, x,
               std::isfinite(estimate) ? estimate : curvature, start);
      return angle;
    }
    last_angle = x;
    last_slope = slope;
    previous_step = std::abs(step);
    if (!(std::abs(x + step) < kHalfPi)) break;
    x += step;
  }
  // Not accepted: the bracketed solve from the last Newton iterate.
  return solve_bracketed(section, polar, options, x, &start);
}

}  // namespace

BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options, InflowStart& start) {
  validate(section, options);
  if (!std::isfinite(start.inflow_angle)) {
    return solve_bracketed(section, polar, options, std::numeric_limits<double>::quiet_NaN(),
                           &start);
  }
  // The first-order prediction from the last solve (bemt.hpp).
  const double predicted =
      start.inflow_angle +
      start.angle_by_tangential_speed * (section.tangential_speed - start.tangential_speed) +
      start.angle_by_climb_speed * (section.climb_speed - start.climb_speed);
  if (!(polar.smooth() && std::abs(predicted) < kHalfPi)) {
    return solve_bracketed(section, polar, options, predicted, &start);
  }
  return fast_newton(section, polar, options, start,
                     {predicted, start.slope_angle, start.slope, start.curvature, kInfinity}, 1);
}

BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options, InflowStart& start,
                                  const BemtNewtonState& state) {
  validate(section, options);
  if (!(polar.smooth() && std::abs(state.angle) < kHalfPi && std::isfinite(state.last_step))) {
    return solve_bemt_inflow_angle(section, polar, options, start);
  }
  return fast_newton(section, polar, options, start, state, 2);
}

namespace {

BemtAngle solve_bracketed(const BemtSection& section, const Polar& polar,
                          const BemtOptions& options, double guess, InflowStart* start) {
  const AnnulusResidual residual(section, polar, options);

  // φ_0: the inflow angle without induced velocity; the element's thrust there picks the side:
  // G(φ_0) = −cos φ_0 · inflow(loading ∝ C_n(φ_0)) has the sign of −C_n(φ_0).
  const double phi_zero = std::atan2(section.climb_speed, section.tangential_speed);
  // α_e = θ − φ must stay inside the polar's range: φ ∈ [θ − α_max, θ − α_min].
  const AngleRange range = polar.angle_range();
  const double phi_lowest = std::max(-kHalfPi, section.pitch - range.highest);
  const double phi_highest = std::min(kHalfPi, section.pitch - range.lowest);
  const auto outside_polar = [&](double phi) {
    return RunError(
        "BEMT at r_s = " + format_precise(section.radius) + " m: no inflow angle with " +
        "the effective angle of attack inside polar '" + polar.name() + "' (" +
        format_precise(range.lowest * kDegreesPerRadian) + " to " +
        format_precise(range.highest * kDegreesPerRadian) +
        " deg) balances blade-element and momentum thrust (the search reached alpha_e = " +
        format_precise((section.pitch - phi) * kDegreesPerRadian) + " deg)");
  };
  if (phi_zero < phi_lowest || phi_zero > phi_highest) throw outside_polar(phi_zero);
  const double speed = std::sqrt(section.tangential_speed * section.tangential_speed +
                                 section.climb_speed * section.climb_speed);
  const double cos_zero = section.tangential_speed / speed, sin_zero = section.climb_speed / speed;
  const PolarCoefficients at_zero = polar.coefficients(section.pitch - phi_zero);
  const double normal_at_zero = at_zero.lift * cos_zero - at_zero.drag * sin_zero;
  if (normal_at_zero == 0.0) {  // no thrust, no inflow: G(φ_0) = 0
    if (start) remember(section, phi_zero, nullptr, 0.0, kNaN, *start);
    BemtAngle angle;
    angle.inflow_angle = phi_zero;
    return angle;
  }

  // The bracket [φ_0, far end], G(φ_0) < 0 when the element lifts at φ_0. At φ = ±90° the
  // sign of G is ±1 when C_D ≥ 0 there (bemt.hpp); a clipped end is evaluated if the Newton
  // iteration needs it (and refused if G has the wrong sign there).
  const bool lifts = normal_at_zero > 0.0;
  const double far_end = lifts ? phi_highest : phi_lowest;
  const double low = lifts ? phi_zero : far_end;
  const double high = lifts ? far_end : phi_zero;
  const auto no_bracket = [&](double end) -> RunError {
    const bool clipped = lifts ? phi_highest < kHalfPi : phi_lowest > -kHalfPi;
    if (clipped) return outside_polar(end);
    return RunError("BEMT at r_s = " + format_precise(section.radius) +
                    " m: no sign change of the residual between phi = " +
                    format_precise(phi_zero * kDegreesPerRadian) + " and " +
                    format_precise(end * kDegreesPerRadian) + " deg (is C_D of polar '" +
                    polar.name() + "' negative at alpha_e = theta -+ 90 deg?)");
  };
  if (!std::isfinite(guess)) {
    // Cold start: the small-angle annulus (docs/model.md (D69), here in the climb and with the
    // lift linearized about φ_0): (σ'/4)(C_L0 − a y) = (φ_0 + y) y for y = φ − φ_0, with
    // σ' = N_b c/(2π r_s), no tip loss.
    const double solidity =
        section.num_blades * section.chord / (2.0 * std::numbers::pi * section.radius);
    const double b = phi_zero + 0.25 * solidity * at_zero.lift_slope;
    const double c = 0.25 * solidity * at_zero.lift;
    const double discriminant = b * b + 4.0 * c;
    double y = 0.0;
    if (discriminant >= 0.0 && b + std::sqrt(discriminant) > 0.0)
      y = 2.0 * c / (b + std::sqrt(discriminant));
    guess = phi_zero + y;
  }
  guess = std::clamp(guess, low, high);
  Evaluation last;
  double last_angle = kNaN, previous_angle = kNaN, previous_slope = kNaN;
  const NewtonRootResult found = find_root_newton(
      [&](double phi, double& slope) {
        previous_angle = last_angle;
        previous_slope = last.residual.by_angle;
        last = residual.evaluate(phi);
        last_angle = phi;
        slope = last.residual.by_angle;
        return last.residual.value;
      },
      guess, low, high, -1.0, 1.0, options.angle_tolerance, options.max_evaluations, no_bracket);
  // The last iterate's partials stand for φ's when it is within the tolerance of φ (a warm
  // start at the answer: the Jacobian after the derivative at the same state).
  BemtAngle angle;
  angle.inflow_angle = found.root;
  angle.evaluations = found.evaluations;
  angle.partials = last.residual;
  angle.has_partials =
      std::isfinite(found.last_point) && std::abs(found.step) <= options.angle_tolerance;
  if (std::isfinite(found.last_point)) {
    angle.sin_inflow_angle = last.sin_phi;
    angle.cos_inflow_angle = last.cos_phi;
    angle.coefficients = last.coefficients;
    carry_section_values(found.step, angle);
  }
  if (start) {
    remember(section, found.root, &last.residual, last_angle,
             curvature_between(previous_angle, previous_slope, last_angle, last.residual.by_angle),
             *start);
  }
  return angle;
}

}  // namespace

BemtAngle solve_bemt_inflow_angle(const BemtSection& section, const Polar& polar,
                                  const BemtOptions& options, double guess) {
  validate(section, options);
  return solve_bracketed(section, polar, options, guess, nullptr);
}

BemtSolution solve_bemt_section(const BemtSection& section, const Polar& polar,
                                const BemtOptions& options) {
  const BemtAngle angle = solve_bemt_inflow_angle(section, polar, options);
  const double phi = angle.inflow_angle;
  const AnnulusResidual residual(section, polar, options);
  const double sin_phi = std::sin(phi);
  const double cos_phi = std::cos(phi);
  const PolarCoefficients coefficients = polar.coefficients(section.pitch - phi);
  BemtSolution solution;
  solution.inflow_angle = phi;
  solution.induced_velocity = section.tangential_speed * std::tan(phi) - section.climb_speed;
  solution.angle_of_attack = section.pitch - phi;
  solution.lift_coefficient = coefficients.lift;
  solution.drag_coefficient = coefficients.drag;
  solution.loss_factor = residual.loss_factor(sin_phi, cos_phi).value;
  solution.relative_speed =
      std::hypot(section.tangential_speed, section.climb_speed + solution.induced_velocity);
  // docs/model.md (D66): ℓ = ½ρcW²C_L ⟂ to the wind, d = ½ρcW²C_D along it.
  const double dynamic_pressure_chord =
      0.5 * section.air_density * section.chord * solution.relative_speed * solution.relative_speed;
  solution.thrust_per_length =
      dynamic_pressure_chord * (coefficients.lift * cos_phi - coefficients.drag * sin_phi);
  solution.in_plane_force_per_length =
      dynamic_pressure_chord * (coefficients.lift * sin_phi + coefficients.drag * cos_phi);
  solution.evaluations = angle.evaluations;
  return solution;
}

}  // namespace rotorbeam
