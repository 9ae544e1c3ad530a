#include "rotorbeam/aero/polar.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
// No section's force coefficients come near this; larger values are a unit or column mix-up.
constexpr double kLargestCoefficient = 1000.0;

[[noreturn]] void throw_not_finite(double angle_of_attack, const std::string& polar_name) {
  throw RunError("polar '" + polar_name + "': the effective angle of attack is not finite (" +
                 format_precise(angle_of_attack) + ")");
}

}  // namespace

// C_L = 2π α_e, C_D = 1.28 sin²α_e; dC_D/dα_e = 1.28 · 2 sin α_e cos α_e = 1.28 sin 2α_e.
PolarCoefficients FlatPlatePolar::coefficients(double angle_of_attack) const {
  if (!std::isfinite(angle_of_attack)) throw_not_finite(angle_of_attack, name());
  const double sine = std::sin(angle_of_attack);
  return {2.0 * std::numbers::pi * angle_of_attack, 1.28 * sine * sine, 2.0 * std::numbers::pi,
          1.28 * std::sin(2.0 * angle_of_attack)};
}

LinearPolar::LinearPolar(double lift_curve_slope, double zero_lift_angle, double drag_constant,
                         double drag_linear, double drag_quadratic)
    : lift_curve_slope_(lift_curve_slope),
      zero_lift_angle_(zero_lift_angle),
      drag_constant_(drag_constant),
      drag_linear_(drag_linear),
      drag_quadratic_(drag_quadratic) {
  const std::pair<const char*, double> inputs[] = {{"lift-curve slope a [1/rad]", lift_curve_slope},
                                                   {"zero-lift angle α_0 [rad]", zero_lift_angle},
                                                   {"c_d0", drag_constant},
                                                   {"c_d1 [1/rad]", drag_linear},
                                                   {"c_d2 [1/rad^2]", drag_quadratic}};
  for (const auto& [what, value] : inputs) {
    if (!std::isfinite(value)) {
      throw InputError(std::string("linear polar: ") + what + " = " + format_precise(value) +
                       " must be finite");
    }
  }
}

PolarCoefficients LinearPolar::coefficients(double angle_of_attack) const {
  if (!std::isfinite(angle_of_attack)) throw_not_finite(angle_of_attack, name());
  const double alpha = angle_of_attack;
  return {lift_curve_slope_ * (alpha - zero_lift_angle_),
          drag_constant_ + (drag_linear_ + drag_quadratic_ * alpha) * alpha, lift_curve_slope_,
          drag_linear_ + 2.0 * drag_quadratic_ * alpha};
}

TablePolar::TablePolar(std::vector<double> angles, std::vector<double> lift,
                       std::vector<double> drag, OutOfRangePolicy policy, std::string name)
    : TablePolar(PolarTable{std::move(angles), std::move(lift), std::move(drag)}, policy,
                 std::move(name)) {}

TablePolar::TablePolar(PolarTable table, OutOfRangePolicy policy, std::string name)
    : table_(std::move(table)), policy_(policy), name_(std::move(name)) {
  const std::string where = "polar '" + name_ + "': ";
  const std::size_t rows = table_.angles.size();
  if (table_.lift.size() != rows || table_.drag.size() != rows) {
    throw InputError(where + "the table has " + std::to_string(rows) + " angles, " +
                     std::to_string(table_.lift.size()) + " C_L and " +
                     std::to_string(table_.drag.size()) + " C_D values; they must match");
  }
  if (rows < 2) {
    throw InputError(where + "the table has " + std::to_string(rows) +
                     " row(s); interpolation needs at least 2");
  }
  if (policy_ != OutOfRangePolicy::error && policy_ != OutOfRangePolicy::clamp) {
    throw InputError(where + "unknown out-of-range policy");
  }
  for (std::size_t i = 0; i < rows; ++i) {
    const std::string row = "row " + std::to_string(i + 1) + " (angle " +
                            format_precise(table_.angles[i] * kDegreesPerRadian) + " deg): ";
    if (!std::isfinite(table_.angles[i]) || !std::isfinite(table_.lift[i]) ||
        !std::isfinite(table_.drag[i])) {
      throw InputError(where + row + "angle, C_L and C_D must be finite");
    }
    if (std::abs(table_.lift[i]) > kLargestCoefficient ||
        std::abs(table_.drag[i]) > kLargestCoefficient) {
      throw InputError(where + row +
                       "|C_L| and |C_D| must be <= 1000 (C_L = " + format_precise(table_.lift[i]) +
                       ", C_D = " + format_precise(table_.drag[i]) + ")");
    }
    if (i > 0 && !(table_.angles[i] > table_.angles[i - 1])) {
      throw InputError(where + row + "angles must be strictly increasing (previous row: " +
                       format_precise(table_.angles[i - 1] * kDegreesPerRadian) + " deg)");
    }
  }
  lift_slopes_.resize(rows - 1);
  drag_slopes_.resize(rows - 1);
  for (std::size_t k = 0; k + 1 < rows; ++k) {
    const double width = table_.angles[k + 1] - table_.angles[k];
    lift_slopes_[k] = (table_.lift[k + 1] - table_.lift[k]) / width;
    drag_slopes_[k] = (table_.drag[k + 1] - table_.drag[k]) / width;
    if (!std::isfinite(lift_slopes_[k]) || !std::isfinite(drag_slopes_[k])) {
      throw InputError(
          where + "rows " + std::to_string(k + 1) + " and " + std::to_string(k + 2) +
          " are too close together for their change of C_L or C_D (the slope overflows)");
    }
  }
}

AngleRange TablePolar::angle_range() const {
  if (policy_ == OutOfRangePolicy::clamp) return {};
  return {table_.angles.front(), table_.angles.back()};
}

PolarCoefficients TablePolar::coefficients(double angle_of_attack) const {
  if (!std::isfinite(angle_of_attack)) throw_not_finite(angle_of_attack, name_);
  const std::vector<double>& angles = table_.angles;
  const std::size_t last = angles.size() - 1;
  // A table over the full circle (-180 to 180 deg, e.g. naca0012.csv) holds every angle: one
  // past ±180 deg (the blade element's α + φ reaches 181 deg) is the same angle inside it.
  constexpr double kFullCircle = 2.0 * std::numbers::pi;
  if ((angle_of_attack < angles.front() || angle_of_attack > angles.back()) &&
      angles.back() - angles.front() >= kFullCircle * (1.0 - 1e-9)) {
    angle_of_attack = std::remainder(angle_of_attack, kFullCircle);
    angle_of_attack = std::clamp(angle_of_attack, angles.front(), angles.back());
  }
  if (angle_of_attack < angles.front() || angle_of_attack > angles.back()) {
    if (policy_ == OutOfRangePolicy::error) {
      throw RunError("polar '" + name_ + "': effective angle of attack " +
                     format_precise(angle_of_attack * kDegreesPerRadian) +
                     " deg is outside the table's range [" +
                     format_precise(angles.front() * kDegreesPerRadian) + ", " +
                     format_precise(angles.back() * kDegreesPerRadian) +
                     "] deg; extend the table or use the clamp policy");
    }
    const std::size_t end = angle_of_attack < angles.front() ? 0 : last;
    return {table_.lift[end], table_.drag[end], 0.0, 0.0};
  }
  // Segment k = [angles[k], angles[k+1]) holds the angle; the last row belongs to the last segment.
  const auto above = std::upper_bound(angles.begin(), angles.end(), angle_of_attack);
  const std::size_t k = std::min(static_cast<std::size_t>(above - angles.begin()), last) - 1;
  const double t = (angle_of_attack - angles[k]) / (angles[k + 1] - angles[k]);
  // (1 − t) y_k + t y_{k+1}: exactly y_k at t = 0 and y_{k+1} at t = 1.
  return {(1.0 - t) * table_.lift[k] + t * table_.lift[k + 1],
          (1.0 - t) * table_.drag[k] + t * table_.drag[k + 1], lift_slopes_[k], drag_slopes_[k]};
}

}  // namespace rotorbeam
