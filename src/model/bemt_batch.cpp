// The BEMT fast path for a chunk of stations at once (station_batch.hpp): the same prediction,
// residual (bemt.cpp's AnnulusResidual, docs/model.md (D68)), Newton step and acceptance as
// the one-station solve, written as loops over the chunk's arrays that GCC vectorizes. The
// elementary functions are libmvec's (vector_math.hpp), in loops of their own; branches are
// selects. Any station whose step is not accepted, or whose state the loops do not cover
// (the momentum theory's vortex-ring and windmill branches), is left to bemt.cpp.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "model/bemt_acceptance.hpp"
#include "model/station_batch.hpp"
#include "model/vector_math.hpp"

namespace rotorbeam::station_batch {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool finite(double value) { return std::abs(value) < kInfinity; }  // false for NaN

}  // namespace

void solve_bemt_chunk(const BemtChunk& chunk, InflowStart* starts, BemtChunkAnswer& answer) {
  using bemt_acceptance::curvature_between;
  const int n = chunk.size;
  const LinearSection& p = chunk.polar;
  const double blades = chunk.num_blades;
  double x[kChunk], sin_x[kChunk], cos_x[kChunk], factor[kChunk], factor_by_angle[kChunk];
  double slope[kChunk], angle_by_tangential[kChunk], angle_by_climb[kChunk], kept_curvature[kChunk];

  // The starts' fields side by side (the loops below then read contiguous arrays), and the
  // prediction φ' + (dφ/dU_t) ΔU_t + (dφ/dV_c) ΔV_c from the last solve (bemt.hpp); a station
  // without one (NaN) is not accepted below.
  double last_slope_angle[kChunk], last_slope[kChunk], last_curvature[kChunk];
  for (int i = 0; i < kChunk; ++i) {
    const InflowStart& s = starts[std::min(i, n - 1)];  // the padding repeats the last station
    x[i] = s.inflow_angle +
           s.angle_by_tangential_speed * (chunk.tangential_speed[i] - s.tangential_speed) +
           s.angle_by_climb_speed * (chunk.climb_speed[i] - s.climb_speed);
    last_slope_angle[i] = s.slope_angle;
    last_slope[i] = s.slope;
    last_curvature[i] = s.curvature;
  }
#pragma omp simd
  for (int i = 0; i < kChunk; ++i) sin_x[i] = std::sin(x[i]);
#pragma omp simd
  for (int i = 0; i < kChunk; ++i) cos_x[i] = std::cos(x[i]);

  // Prandtl's F_tip = (4/π) arcsin(√(m/2)), m = 1 − e^{−f}, f = (N_b/2)(R − r_s)/(r_s |sin φ|),
  // one form for every f (bemt.cpp switches to arccos e^{−f} beyond f = 0.5 for speed only),
  // and dF/dφ = (2/π) (1 − m)/√(m (2 − m)) · (−f cot φ).
  if (chunk.tip_loss) {
    double exponent[kChunk], m[kChunk], root[kChunk];
#pragma omp simd
    for (int i = 0; i < kChunk; ++i) {
      exponent[i] = 0.5 * blades * (chunk.rotor_radius - chunk.radius[i]) /
                    (chunk.radius[i] * std::abs(sin_x[i]));
      m[i] = -exponent[i];
    }
#pragma omp simd
    for (int i = 0; i < kChunk; ++i) m[i] = -std::expm1(m[i]);
#pragma omp simd
    for (int i = 0; i < kChunk; ++i) root[i] = std::sqrt(0.5 * m[i]);
#pragma omp simd
    for (int i = 0; i < kChunk; ++i) factor[i] = std::asin(root[i]);
#pragma omp simd
    for (int i = 0; i < kChunk; ++i) {
      factor[i] *= 4.0 / std::numbers::pi;
      const double by_exponent =
          (2.0 / std::numbers::pi) * (1.0 - m[i]) / std::sqrt(m[i] * (2.0 - m[i]));
      factor_by_angle[i] = by_exponent * (-exponent[i] * cos_x[i] / sin_x[i]);
    }
  } else {
    for (int i = 0; i < kChunk; ++i) {
      factor[i] = 1.0;
      factor_by_angle[i] = 0.0;
    }
  }

  // The residual G and its partials (bemt.cpp, AnnulusResidual::evaluate), the Newton step,
  // its acceptance, and the section values carried to the root.
  const double tolerance = chunk.angle_tolerance;
#pragma omp simd
  for (int i = 0; i < kChunk; ++i) {
    const double u = chunk.tangential_speed[i], v = chunk.climb_speed[i];
    const double s = sin_x[i], c = cos_x[i];
    const double alpha = chunk.pitch[i] - x[i];
    const double lift = p.lift_slope * (alpha - p.zero_lift_angle);
    const double drag = p.drag0 + (p.drag1 + p.drag2 * alpha) * alpha;
    const double drag_slope = p.drag1 + 2.0 * p.drag2 * alpha;
    const double normal = lift * c - drag * s;
    const double normal_by_angle = -p.lift_slope * c - lift * s + drag_slope * s - drag * c;
    const double thrust_per_normal_by_speed = blades * chunk.air_density * chunk.chord * u;
    const double thrust_per_normal = 0.5 * thrust_per_normal_by_speed * u;
    const double scaled_thrust = thrust_per_normal * normal;  // (dT/dr) cos²φ [N/m]
    const double inverse_factor = 1.0 / factor[i];
    const double loading_per_thrust =
        (0.25 / std::numbers::pi) / (chunk.air_density * chunk.radius[i]) * inverse_factor;
    // momentum_inflow_of_loading's climb branch, mirrored for a downward loading; the
    // vortex-ring and windmill states (σ V < 0) are not accepted.
    const double loading = scaled_thrust * loading_per_thrust;
    const double sign = loading < 0.0 ? -1.0 : 1.0;
    const double climb = v * c;
    const double half = 0.5 * sign * climb;
    const double up_loading = sign * loading;
    const double root = std::sqrt(half * half + up_loading);
    const double product = root * (half + root);
    const double inverse = 1.0 / product;
    const double induced = sign * up_loading * root * inverse;
    const double by_loading = 0.5 * (half + root) * inverse;
    const double by_climb = -sign * induced * by_loading;
    const bool climb_branch =
        (half >= 0.0) & (root > 1e-150) & (root < 1e150) & (product > 0.0) & (product < kInfinity);
    const double by_thrust = by_loading * loading_per_thrust;
    const double value = u * s - v * c - induced;
    const double thrust_by_angle =
        thrust_per_normal * normal_by_angle - scaled_thrust * factor_by_angle[i] * inverse_factor;
    const double by_angle = u * c + v * s - (by_thrust * thrust_by_angle - by_climb * v * s);
    const double by_tangential = s - by_thrust * thrust_per_normal_by_speed * normal;
    const double by_climb_speed = -c * (1.0 + by_climb);
    const double step = -value / by_angle;

    const double estimate = curvature_between(last_slope_angle[i], last_slope[i], x[i], by_angle);
    const double stored = last_curvature[i];
    const double curvature =
        finite(estimate) ? (finite(stored) ? std::max(stored, estimate) : estimate) : stored;
    const double bound =
        finite(curvature) ? std::max(curvature, bemt_acceptance::kCurvatureFloor) : 0.0;
    const bool small = (std::abs(step) <= tolerance) |
                       (finite(curvature) &
                        (bemt_acceptance::kCurvatureSafety * bound * step * step <= tolerance));
    const bool accepted = climb_branch & small & finite(step) & finite(by_angle) &
                          (by_angle != 0.0) & (std::abs(x[i]) < kHalfPi) & finite(alpha) &
                          (factor[i] > 0.0) & finite(value) & (u > 0.0);
    answer.accepted[i] = accepted;
    const double phi = x[i] + step;
    answer.inflow_angle[i] = phi;
    // sin, cos to O(step³), the coefficients to O(step²) (bemt.cpp, carry_section_values)
    const double half_square = 0.5 * step * step;
    answer.sin_phi[i] = s * (1.0 - half_square) + c * step;
    answer.cos_phi[i] = c * (1.0 - half_square) - s * step;
    answer.lift_coefficient[i] = lift - p.lift_slope * step;
    answer.drag_coefficient[i] = drag - drag_slope * step;
    // What bemt.cpp's remember() keeps, written below for the accepted stations only.
    slope[i] = by_angle;
    angle_by_tangential[i] = -by_tangential / by_angle;
    angle_by_climb[i] = -by_climb_speed / by_angle;
    kept_curvature[i] = finite(estimate) ? estimate : curvature;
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
