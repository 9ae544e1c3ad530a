#pragma once
// Leishman's vortex-ring fit of the induced velocity (momentum_inflow.hpp), shared by the
// one-station momentum theory (momentum_inflow.cpp) and the chunked BEMT (bemt_batch.cpp):
// v_i/v_h = κ + k1 x + k2 x² + k3 x³ + k4 x⁴ at x = V/v_h ∈ [−2, 0], blended linearly so
// that the curve meets the windmill branch's value 1 at x = −2.

namespace rotorbeam::vortex_ring_fit {

inline constexpr double kKappa = 1.15;
inline constexpr double kK1 = -1.125;
inline constexpr double kK2 = -1.372;
inline constexpr double kK3 = -1.718;
inline constexpr double kK4 = -0.655;

constexpr double fit(double x) { return kKappa + x * (kK1 + x * (kK2 + x * (kK3 + x * kK4))); }
constexpr double fit_slope(double x) {
  return kK1 + x * (2.0 * kK2 + x * (3.0 * kK3 + x * 4.0 * kK4));
}
/// The slope c of the blend that makes fit(x)/κ + c x equal 1 at x = −2.
inline constexpr double kBlendSlope = (fit(-2.0) / kKappa - 1.0) / 2.0;

}  // namespace rotorbeam::vortex_ring_fit
