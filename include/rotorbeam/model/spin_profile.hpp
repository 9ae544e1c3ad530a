#pragma once
// A prescribed hub speed θ̇(t) (docs/model.md (D90)): the smooth spin-up
//   θ̇(t) = (ω_s/T_s) (t − (T_s/2π) sin(2πt/T_s))   for 0 ≤ t ≤ T_s,   ω_s after,
// or a table of (t, θ̇) interpolated by a monotone piecewise cubic (Fritsch–Carlson, the
// slopes of Fritsch & Butland; SciPy's PchipInterpolator): θ̇ is C¹, so θ̈ and the drive
// torque are continuous, and a table that does not overshoot its target speed is not made
// to by the interpolation. Each gives θ̈ = dθ̇/dt and θ − θ(0) = ∫θ̇ dt in closed form.

#include <array>
#include <string>
#include <vector>

namespace rotorbeam {

/// [hub] motion: the hub turned by the torque and the controller, or driven at a given speed.
enum class HubMotion { free, prescribed };

inline constexpr std::array kHubMotions{HubMotion::free, HubMotion::prescribed};

/// "free" | "prescribed": the name in configurations, messages and files.
constexpr const char* to_string(HubMotion motion) {
  switch (motion) {
    case HubMotion::free:
      return "free";
    case HubMotion::prescribed:
      return "prescribed";
  }
  return "?";
}

/// The hub's prescribed motion at one time.
struct SpinSample {
  double angle = 0.0;                 ///< θ(t) − θ(0) [rad]
  double angular_velocity = 0.0;      ///< θ̇(t) [rad/s]
  double angular_acceleration = 0.0;  ///< θ̈(t) [rad/s²]
};

class SpinProfile {
 public:
  enum class Kind { spin_up, table };
  /// A table's limits: beyond them a row is surely a typo (and its slopes could overflow).
  static constexpr double kFastestSpeed = 1e6;       ///< |θ̇| [rad/s]
  static constexpr double kLongestTime = 1e6;        ///< t [s]
  static constexpr double kShortestInterval = 1e-9;  ///< t_i+1 − t_i [s]

  /// The smooth spin-up to `final_speed` ω_s [rad/s] in `duration` T_s [s] (D90). InputError
  /// (naming hub.spin_up_speed / hub.spin_up_time) unless ω_s is finite and T_s finite, > 0.
  static SpinProfile spin_up(double final_speed, double duration);
  /// θ̇ through the rows (times [s], speeds [rad/s]), monotone cubic between them and held at
  /// the last speed after the last time. InputError (naming `source`) unless there are at least
  /// 2 rows, all finite, |θ̇| ≤ kFastestSpeed, the times increasing from 0 to at most
  /// kLongestTime by at least kShortestInterval.
  static SpinProfile table(std::vector<double> times, std::vector<double> speeds,
                           const std::string& source);

  /// θ − θ(0), θ̇, θ̈ at `time` ≥ 0 [s]. O(log rows), no allocation.
  SpinSample at(double time) const;

  Kind kind() const { return kind_; }
  double spin_up_speed() const { return final_speed_; }          ///< ω_s [rad/s] (spin-up)
  double spin_up_time() const { return duration_; }              ///< T_s [s] (spin-up)
  const std::vector<double>& times() const { return times_; }    ///< rows' t [s] (table)
  const std::vector<double>& speeds() const { return speeds_; }  ///< rows' θ̇ [rad/s] (table)
  /// The rows' interpolation slopes dθ̇/dt at the rows [rad/s²] (table).
  const std::vector<double>& slopes() const { return slopes_; }
  const std::string& source() const { return source_; }  ///< the table's file (table)

 private:
  SpinProfile() = default;
  Kind kind_ = Kind::spin_up;
  double final_speed_ = 0.0;  // [rad/s]
  double duration_ = 0.0;     // [s]
  std::vector<double> times_, speeds_, slopes_;
  std::vector<double> angles_;  // θ(t_i) − θ(0) [rad]
  std::string source_;
};

}  // namespace rotorbeam
