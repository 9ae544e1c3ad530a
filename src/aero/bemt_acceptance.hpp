#pragma once
// When the BEMT fast path accepts a Newton step (bemt.hpp), shared by the one-station solve
// (bemt.cpp) and the solve of a chunk of stations at once (bemt_batch.cpp).
//
// After one Newton step δ from x, the error is |G_φφ(ξ)/(2 G_φ(x))| δ² for some ξ between x
// and the root. K, the curvature estimated from the slopes of the last two evaluations (at
// most a time step's change of φ apart, about 1e-5 rad, so it is G_φφ's value within that of
// x), is taken at least kCurvatureFloor (the G_φφ/G_φ of U_t sin φ alone is tan φ; the
// momentum term's √ adds O(1) near zero thrust) and kCurvatureSafety times over: a step is
// accepted when kCurvatureSafety K δ² ≤ the tolerance, i.e. |δ| ≲ 1.6e-7 rad at 1e-13 rad.
// Slopes closer than kCurvatureInterval give no estimate (their difference would be
// round-off).

#include <cmath>
#include <limits>

namespace rotorbeam::bemt_acceptance {

inline constexpr double kCurvatureSafety = 4.0;
inline constexpr double kCurvatureFloor = 1.0;       // [1/rad]
inline constexpr double kCurvatureInterval = 1e-12;  // [rad]
inline constexpr int kFastSteps = 3;                 // Newton steps before the bracketed solve

/// |ΔG_φ/Δφ| / (2|G_φ|) between the slopes s0 at a0 and s1 at a1 [1/rad] (angles [rad],
/// slopes [m/s per rad]), NaN when the angles are too close or s0 is not known. No branches
/// (the batch solve calls it in a vectorized loop).
inline double curvature_between(double a0, double s0, double a1, double s1) {
  const double d = a1 - a0;
  const double estimate = std::abs(s1 - s0) / (2.0 * std::abs(d * s1));
  const bool known =
      (std::abs(d) > kCurvatureInterval) & (std::abs(s0) < std::numeric_limits<double>::infinity());
  return known ? estimate : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rotorbeam::bemt_acceptance
