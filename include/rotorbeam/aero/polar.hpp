#pragma once
// Airfoil polars (docs/model.md §13, "Polars"): the section's lift and drag coefficients as
// functions of the effective angle of attack α_e, with their slopes for Jacobians. Lift is
// perpendicular to the relative wind, drag along it; the blade-element code resolves them.
// Every angle here is in radians; tables read from files in degrees are converted by the
// reader (rotorbeam/io/polar_csv.hpp).

#include <limits>
#include <string>
#include <vector>

namespace rotorbeam {

/// C_L, C_D and their slopes at one effective angle of attack.
struct PolarCoefficients {
  double lift = 0.0;        ///< C_L [-]
  double drag = 0.0;        ///< C_D [-]
  double lift_slope = 0.0;  ///< dC_L/dα_e [1/rad]
  double drag_slope = 0.0;  ///< dC_D/dα_e [1/rad]
};

/// The angles of attack where a polar gives values: [lowest, highest] [rad], ±∞ if unbounded.
struct AngleRange {
  double lowest = -std::numeric_limits<double>::infinity();  ///< [rad]
  double highest = std::numeric_limits<double>::infinity();  ///< [rad]
};

/// The lift and drag of a section against its effective angle of attack α_e [rad].
/// Implementations are immutable after construction and safe to share between threads.
class Polar {
 public:
  virtual ~Polar() = default;
  /// C_L, C_D and slopes at α_e [rad]. RunError if α_e is not finite, or lies outside a
  /// table whose policy is OutOfRangePolicy::error.
  virtual PolarCoefficients coefficients(double angle_of_attack) const = 0;
  /// Where coefficients() gives values [rad] (a table with the error policy: its rows).
  virtual AngleRange angle_range() const { return {}; }
  virtual std::string name() const = 0;
  /// Whether C_L and C_D are smooth (twice continuously differentiable) in α_e over the whole
  /// range, so that a Newton step's error follows from the residual's curvature (bemt.hpp's
  /// fast path relies on it; a table's slopes jump at its rows).
  virtual bool smooth() const { return false; }

  double lift_coefficient(double angle_of_attack) const {
    return coefficients(angle_of_attack).lift;
  }  ///< C_L [-]
  double drag_coefficient(double angle_of_attack) const {
    return coefficients(angle_of_attack).drag;
  }  ///< C_D [-]
  double lift_slope(double angle_of_attack) const {
    return coefficients(angle_of_attack).lift_slope;
  }  ///< [1/rad]
  double drag_slope(double angle_of_attack) const {
    return coefficients(angle_of_attack).drag_slope;
  }  ///< [1/rad]
};

/// The paper's flat plate (docs/model.md (D16), §13): C_L = 2π α_e, C_D = 1.28 sin²α_e.
/// Defined for every angle, physically meaningful only for small |α_e| (the paper: ≤ 5°);
/// it has no stall and no profile drag.
class FlatPlatePolar final : public Polar {
 public:
  PolarCoefficients coefficients(double angle_of_attack) const override;
  std::string name() const override { return "flat-plate"; }
  bool smooth() const override { return true; }
};

/// A linear section (docs/model.md §13): C_L = a (α_e − α_0), C_D = c_d0 + c_d1 α_e + c_d2 α_e².
/// No stall: use it for attached flow only. InputError for a non-finite coefficient.
class LinearPolar final : public Polar {
 public:
  LinearPolar(double lift_curve_slope, double zero_lift_angle, double drag_constant,
              double drag_linear = 0.0, double drag_quadratic = 0.0);
  PolarCoefficients coefficients(double angle_of_attack) const override;
  std::string name() const override { return "linear"; }
  bool smooth() const override { return true; }

  double lift_curve_slope() const { return lift_curve_slope_; }  ///< a [1/rad]
  double zero_lift_angle() const { return zero_lift_angle_; }    ///< α_0 [rad]
  double drag_constant() const { return drag_constant_; }        ///< c_d0 [-]
  double drag_linear() const { return drag_linear_; }            ///< c_d1 [1/rad]
  double drag_quadratic() const { return drag_quadratic_; }      ///< c_d2 [1/rad²]

 private:
  double lift_curve_slope_;  ///< a [1/rad]
  double zero_lift_angle_;   ///< α_0 [rad]
  double drag_constant_;     ///< c_d0 [-]
  double drag_linear_;       ///< c_d1 [1/rad]
  double drag_quadratic_;    ///< c_d2 [1/rad²]
};

/// What a table does with an angle outside its first and last rows.
enum class OutOfRangePolicy {
  error,  ///< RunError naming the angle in degrees and the table's range
  clamp,  ///< the end row's C_L and C_D, with zero slopes (the slopes of the clamped curve)
};

/// Rows of a polar table, as read from a file or built in memory.
struct PolarTable {
  std::vector<double> angles;  ///< α_e [rad], strictly increasing
  std::vector<double> lift;    ///< C_L [-] at each angle
  std::vector<double> drag;    ///< C_D [-] at each angle
};

/// A tabulated polar, interpolated linearly between rows: exact at the rows, continuous,
/// and its slopes are piecewise constant (the slope of the segment; at a row shared by two
/// segments, the segment above it, at the last row the last segment). The slopes jump at
/// the rows, which a derivative-free bracketed solver (bemt.hpp) does not mind; a Jacobian
/// taken exactly at a row sees the one-sided slope.
///
/// InputError unless the table has at least 2 rows, equally many angles, C_L and C_D, all
/// finite, strictly increasing angles, |C_L|, |C_D| ≤ 1000 (beyond any section: a unit or
/// column mistake) and segment slopes that are finite.
class TablePolar final : public Polar {
 public:
  explicit TablePolar(PolarTable table, OutOfRangePolicy policy = OutOfRangePolicy::error,
                      std::string name = "table");
  TablePolar(std::vector<double> angles, std::vector<double> lift, std::vector<double> drag,
             OutOfRangePolicy policy = OutOfRangePolicy::error, std::string name = "table");

  PolarCoefficients coefficients(double angle_of_attack) const override;
  AngleRange angle_range() const override;
  std::string name() const override { return name_; }

  const PolarTable& table() const { return table_; }
  OutOfRangePolicy policy() const { return policy_; }

 private:
  PolarTable table_;
  std::vector<double> lift_slopes_;  ///< per segment [1/rad]
  std::vector<double> drag_slopes_;  ///< per segment [1/rad]
  OutOfRangePolicy policy_;
  std::string name_;
};

}  // namespace rotorbeam
