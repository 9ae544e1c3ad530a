// The BEMT fast path for a chunk of stations at once (station_batch.hpp): the same prediction,
// residual (bemt.cpp's AnnulusResidual, docs/model.md (D68)), Newton step and acceptance as
// the one-station solve, written as loops over the chunk's arrays that GCC vectorizes. The
// elementary functions are libmvec's (vector_math.hpp), in loops of their own; branches are
// selects. Any station whose step is not accepted, or whose state the loops do not cover (a
// square root out of range in momentum theory, no thrust in descent), is left to bemt.cpp:
// from its second Newton step where the first one is usable (BemtNewtonState).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "aero/bemt_acceptance.hpp"
#include "aero/station_batch.hpp"
#include "aero/vector_math.hpp"
#include "aero/vortex_ring_fit.hpp"

namespace rotorbeam::station_batch {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool finite(double value) { return std::abs(value) < kInfinity; }  // false for NaN

// momentum_inflow.cpp's upward_thrust_inflow for a loading w ≥ 0 [m²/s²] and climb speed V
// [m/s], every branch computed and the right one selected (a vectorized loop has no
// branches): the climb (V ≥ 0), the windmill branch (V + 2 v_h < 0) and Leishman's
// vortex-ring fit between them, with ∂v/∂w [s/m] and ∂v/∂V [-]. `fine` is false where
// momentum_inflow.cpp takes another form (a √ out of range, v_h = 0 in descent, b = 0 at the
// windmill boundary): the one-station solve does those.
struct UpwardInflow {
  double velocity, by_loading, by_climb_speed;
  bool fine;
};
// Without kDescent only the climb branch (a lane in descent is not fine): the chunk's loop
// takes the cheaper form when no station descends.
template <bool kDescent>
inline UpwardInflow upward_inflow(double loading, double climb_speed) {
  using namespace vortex_ring_fit;
  // Climb: v = w/(V/2 + √((V/2)² + w)), ∂v/∂w = 1/(2√(…)), ∂v/∂V = −v ∂v/∂w.
  const double half = 0.5 * climb_speed;
  const double root = std::sqrt(half * half + loading);
  const double product = root * (half + root);
  const double inverse = 1.0 / product;
  const double climb_velocity = loading * root * inverse;
  const double climb_by_loading = 0.5 * (half + root) * inverse;
  const bool climb_fine =
      (root > 1e-150) & (root < 1e150) & (product > 0.0) & (product < kInfinity);
  if constexpr (!kDescent) {
    return {climb_velocity, climb_by_loading, -climb_velocity * climb_by_loading,
            (climb_fine & (climb_speed >= 0.0)) != 0};
  }
  // Windmill: v = w/(a + b), a = −V/2, b = √(a − v_h) √(a + v_h); ∂v/∂w = 1/(2b), ∂v/∂V = v/(2b).
  const double hover = std::sqrt(loading);  // v_h
  const double a = -half;
  const double b = std::sqrt(std::abs(a - hover)) * std::sqrt(std::abs(a + hover));
  const double inverse_b = 1.0 / b;
  const double windmill_velocity = loading / (a + b);
  // Vortex ring: v = v_h f(x), x = V/v_h clamped to [−2, 0].
  const double inverse_hover = 1.0 / hover;
  const double x = std::clamp(climb_speed * inverse_hover, -2.0, 0.0);
  const double ratio = fit(x) / kKappa + kBlendSlope * x;
  const double ratio_slope = fit_slope(x) / kKappa + kBlendSlope;
  const bool climbing = climb_speed >= 0.0;
  const bool windmill = !climbing & (climb_speed + 2.0 * hover < 0.0);
  UpwardInflow result;
  result.velocity = climbing ? climb_velocity : (windmill ? windmill_velocity : hover * ratio);
  result.by_loading =
      climbing ? climb_by_loading
               : (windmill ? 0.5 * inverse_b : (ratio - x * ratio_slope) * 0.5 * inverse_hover);
  result.by_climb_speed = climbing ? -climb_velocity * climb_by_loading
                                   : (windmill ? 0.5 * windmill_velocity * inverse_b : ratio_slope);
  const bool windmill_fine = (b > 0.0) & (b < kInfinity);
  const bool ring_fine = (hover > 0.0) & (hover < kInfinity);
  result.fine =
      (climbing & climb_fine) | (windmill & windmill_fine) | (!climbing & !windmill & ring_fine);
  return result;
}

}  // namespace

void solve_bemt_chunk(const BemtChunk& chunk, InflowStart* starts, BemtChunkAnswer& answer) {
  using bemt_acceptance::curvature_between;
  const int n = chunk.size;
  const int lanes = padded(n);
  const LinearSection& p = chunk.polar;
  const double blades = chunk.num_blades;
  double x[kChunk], sin_x[kChunk], cos_x[kChunk], factor[kChunk], factor_by_angle[kChunk];
  double slope[kChunk], angle_by_tangential[kChunk], angle_by_climb[kChunk], kept_curvature[kChunk];

  // The starts' fields side by side (the loops below then read contiguous arrays), and the
  // prediction φ' + (dφ/dU_t) ΔU_t + (dφ/dV_c) ΔV_c from the last solve (bemt.hpp); a station
  // without one (NaN) is not accepted below.
  double last_slope_angle[kChunk], last_slope[kChunk], last_curvature[kChunk];
  for (int i = 0; i < lanes; ++i) {
    const InflowStart& s = starts[std::min(i, n - 1)];  // the padding repeats the last station
    x[i] = s.inflow_angle +
           s.angle_by_tangential_speed * (chunk.tangential_speed[i] - s.tangential_speed) +
           s.angle_by_climb_speed * (chunk.climb_speed[i] - s.climb_speed);
    last_slope_angle[i] = s.slope_angle;
    last_slope[i] = s.slope;
    last_curvature[i] = s.curvature;
  }
  double inverse_radius[kChunk];  // 1/r_s [1/m]
#pragma omp simd
  for (int i = 0; i < lanes; ++i) inverse_radius[i] = 1.0 / chunk.radius[i];
#pragma omp simd
  for (int i = 0; i < lanes; ++i) sin_x[i] = std::sin(x[i]);
#pragma omp simd
  for (int i = 0; i < lanes; ++i) cos_x[i] = std::cos(x[i]);

  // Prandtl's F_tip = (4/π) arcsin(√(m/2)), m = 1 − e^{−f}, f = (N_b/2)(R − r_s)/(r_s |sin φ|),
  // one form for every f (bemt.cpp switches to arccos e^{−f} beyond f = 0.5 for speed only),
  // and dF/dφ = (2/π) (1 − m)/√(m (2 − m)) · (−f cot φ).
  if (chunk.tip_loss) {
    double exponent[kChunk], m[kChunk], root[kChunk], inverse_sin[kChunk];
#pragma omp simd
    for (int i = 0; i < lanes; ++i) {
      inverse_sin[i] = 1.0 / sin_x[i];
      exponent[i] = 0.5 * blades * (chunk.rotor_radius - chunk.radius[i]) * inverse_radius[i] *
                    std::abs(inverse_sin[i]);
      m[i] = -exponent[i];
    }
#pragma omp simd
    for (int i = 0; i < lanes; ++i) m[i] = -std::expm1(m[i]);
#pragma omp simd
    for (int i = 0; i < lanes; ++i) root[i] = std::sqrt(0.5 * m[i]);
#pragma omp simd
    for (int i = 0; i < lanes; ++i) factor[i] = std::asin(root[i]);
#pragma omp simd
    for (int i = 0; i < lanes; ++i) {
      factor[i] *= 4.0 / std::numbers::pi;
      const double by_exponent =
          (2.0 / std::numbers::pi) * (1.0 - m[i]) / std::sqrt(m[i] * (2.0 - m[i]));
      factor_by_angle[i] = by_exponent * (-exponent[i] * cos_x[i] * inverse_sin[i]);
    }
  } else {
    for (int i = 0; i < lanes; ++i) {
      factor[i] = 1.0;
      factor_by_angle[i] = 0.0;
    }
  }

  // The residual G and its partials (bemt.cpp, AnnulusResidual::evaluate), the Newton step,
  // its acceptance, and the section values carried to the root.
  const double tolerance = chunk.angle_tolerance;
  const double inverse_density = 1.0 / chunk.air_density;  // [m³/kg]
  const double half_density = 0.5 * chunk.air_density;     // ½ρ [kg/m³]
  bool descent = false;  // a station whose momentum theory may leave the climb branch
  for (int i = 0; i < lanes; ++i) descent |= !(chunk.climb_speed[i] >= 0.0);
  const auto residual_and_step = [&]<bool kDescent>() {
#pragma omp simd
    for (int i = 0; i < lanes; ++i) {
      const double u = chunk.tangential_speed[i], v = chunk.climb_speed[i];
      const double s = sin_x[i], c = cos_x[i];
      const double alpha = chunk.pitch[i] - x[i];
      const double lift = p.lift_slope * (alpha - p.zero_lift_angle);
      const double drag = p.drag0 + (p.drag1 + p.drag2 * alpha) * alpha;
      const double drag_slope = p.drag1 + 2.0 * p.drag2 * alpha;
      const double normal = lift * c - drag * s;
      const double normal_by_angle = -p.lift_slope * c - lift * s + drag_slope * s - drag * c;
      const double thrust_per_normal_by_speed = blades * chunk.air_density * chunk.chord[i] * u;
      const double thrust_per_normal = 0.5 * thrust_per_normal_by_speed * u;
      const double scaled_thrust = thrust_per_normal * normal;  // (dT/dr) cos²φ [N/m]
      const double inverse_factor = 1.0 / factor[i];
      const double loading_per_thrust =  // 1/(2ρ · 2π r_s F) [m/kg]
          (0.25 / std::numbers::pi) * inverse_density * inverse_radius[i] * inverse_factor;
      // momentum_inflow_of_loading, mirrored for a downward loading (v(w, V) = −v(−w, −V),
      // both partials keep their sign).
      const double loading = scaled_thrust * loading_per_thrust;
      const double sign = loading < 0.0 ? -1.0 : 1.0;
      const double climb = v * c;
      const UpwardInflow up = upward_inflow<kDescent>(sign * loading, sign * climb);
      const double induced = sign * up.velocity;
      const double by_loading = up.by_loading;
      const double by_climb = up.by_climb_speed;
      const double by_thrust = by_loading * loading_per_thrust;
      const double value = u * s - v * c - induced;
      const double thrust_by_angle =
          thrust_per_normal * normal_by_angle - scaled_thrust * factor_by_angle[i] * inverse_factor;
      const double by_angle = u * c + v * s - (by_thrust * thrust_by_angle - by_climb * v * s);
      const double by_tangential = s - by_thrust * thrust_per_normal_by_speed * normal;
      const double by_climb_speed = -c * (1.0 + by_climb);
      const double inverse_slope = 1.0 / by_angle;
      const double step = -value * inverse_slope;

      const double estimate = curvature_between(last_slope_angle[i], last_slope[i], x[i], by_angle);
      const double stored = last_curvature[i];
      const double curvature =
          finite(estimate) ? (finite(stored) ? std::max(stored, estimate) : estimate) : stored;
      const double bound =
          finite(curvature) ? std::max(curvature, bemt_acceptance::kCurvatureFloor) : 0.0;
      const bool small = (std::abs(step) <= tolerance) |
                         (finite(curvature) &
                          (bemt_acceptance::kCurvatureSafety * bound * step * step <= tolerance));
      // The evaluation is sound (the momentum form matched, everything finite, a turning
      // rotor): then its step is either accepted or a start for the one-station solve's second
      // step (bemt.cpp, fast_newton).
      const bool sound = up.fine & finite(step) & finite(by_angle) & (by_angle != 0.0) &
                         (std::abs(x[i]) < kHalfPi) & finite(alpha) & (factor[i] > 0.0) &
                         finite(value) & (u > 0.0);
      answer.accepted[i] = sound & small;
      answer.continues[i] = sound & !small & (std::abs(x[i] + step) < kHalfPi);
      answer.evaluation_angle[i] = x[i];
      answer.slope[i] = by_angle;
      answer.curvature[i] = curvature;
      const double phi = x[i] + step;
      answer.inflow_angle[i] = phi;
      // sin, cos to O(step³), the coefficients to O(step²) (bemt.cpp, carry_section_values),
      // and the loads (D65)–(D66) there, W = U_t/cos φ (blade_element.cpp, element_at_angle).
      const double half_square = 0.5 * step * step;
      const double sin_phi = s * (1.0 - half_square) + c * step;
      const double cos_phi = c * (1.0 - half_square) - s * step;
      const double lift_phi = lift - p.lift_slope * step;
      const double drag_phi = drag - drag_slope * step;
      const double q = half_density * chunk.chord[i] * u * u / (cos_phi * cos_phi);
      answer.thrust_per_length[i] = q * (lift_phi * cos_phi - drag_phi * sin_phi);
      answer.in_plane_force_per_length[i] = q * (lift_phi * sin_phi + drag_phi * cos_phi);
      // What bemt.cpp's remember() keeps, written below for the accepted stations only.
      slope[i] = by_angle;
      angle_by_tangential[i] = -by_tangential * inverse_slope;
      angle_by_climb[i] = -by_climb_speed * inverse_slope;
      kept_curvature[i] = finite(estimate) ? estimate : curvature;
    }
  };
  if (descent) {
    residual_and_step.template operator()<true>();
  } else {
    residual_and_step.template operator()<false>();
  }
  for (int i = 0; i < n; ++i) {
    if (!answer.accepted[i]) continue;
    InflowStart& start = starts[i];
    start.inflow_angle = answer.inflow_angle[i];
    start.tangential_speed = chunk.tangential_speed[i];
    start.climb_speed = chunk.climb_speed[i];
    start.angle_by_tangential_speed = angle_by_tangential[i];
    start.angle_by_climb_speed = angle_by_climb[i];
    start.slope_angle = x[i];
    start.slope = slope[i];
    if (finite(kept_curvature[i])) start.curvature = kept_curvature[i];
  }
}

}  // namespace rotorbeam::station_batch
