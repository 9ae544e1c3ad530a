#include "rotorbeam/model/spin_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

SpinProfile SpinProfile::spin_up(double final_speed, double duration) {
  if (!std::isfinite(final_speed)) {
    throw InputError("hub.spin_up_speed = " + format_number(final_speed) +
                     ": must be a finite speed [rad/s]");
  }
  if (!std::isfinite(duration) || duration <= 0.0) {
    throw InputError("hub.spin_up_time = " + format_number(duration) +
                     ": must be a positive duration [s]");
  }
  SpinProfile profile;
  profile.kind_ = Kind::spin_up;
  profile.final_speed_ = final_speed;
  profile.duration_ = duration;
  return profile;
}

SpinProfile SpinProfile::table(std::vector<double> times, std::vector<double> speeds,
                               const std::string& source) {
  const std::size_t rows = times.size();
  if (rows < 2 || speeds.size() != rows) {
    throw InputError(source + ": a speed table needs at least 2 rows of time, angular_velocity");
  }
  for (std::size_t i = 0; i < rows; ++i) {
    if (!std::isfinite(times[i]) || !std::isfinite(speeds[i])) {
      throw InputError(source + ": row " + std::to_string(i + 1) + " is not finite");
    }
    if (i > 0 && !(times[i] - times[i - 1] >= kShortestInterval)) {
      throw InputError(source + ": time " + format_number(times[i]) + " s of row " +
                       std::to_string(i + 1) + " does not increase by " +
                       format_number(kShortestInterval) + " s at least");
    }
    if (!(times[i] <= kLongestTime) || !(std::abs(speeds[i]) <= kFastestSpeed)) {
      throw InputError(source + ": row " + std::to_string(i + 1) +
                       " is outside |θ̇| <= " + format_number(kFastestSpeed) +
                       " rad/s, t <= " + format_number(kLongestTime) + " s");
    }
  }
  if (times.front() != 0.0) {
    throw InputError(source + ": the first time is " + format_number(times.front()) +
                     " s; a speed table starts at t = 0");
  }
  // Fritsch–Butland slopes (weighted harmonic mean of the secants, zero at a local extremum)
  // and SciPy's shape-preserving three-point ends: a monotone C¹ cubic.
  std::vector<double> widths(rows - 1), secants(rows - 1);
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    widths[i] = times[i + 1] - times[i];
    secants[i] = (speeds[i + 1] - speeds[i]) / widths[i];  // ≤ 2e15 rad/s² by the limits
  }
  std::vector<double> slopes(rows, 0.0);
  if (rows == 2) {
    slopes[0] = slopes[1] = secants[0];
  } else {
    for (std::size_t i = 1; i + 1 < rows; ++i) {
      const double left = secants[i - 1], right = secants[i];
      if (left * right <= 0.0) continue;
      const double w1 = 2.0 * widths[i] + widths[i - 1];
      const double w2 = widths[i] + 2.0 * widths[i - 1];
      slopes[i] = (w1 + w2) / (w1 / left + w2 / right);
    }
    const auto end_slope = [](double h0, double h1, double d0, double d1) {
      double slope = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
      if (slope * d0 <= 0.0) return 0.0;
      if (d0 * d1 < 0.0 && std::abs(slope) > 3.0 * std::abs(d0)) return 3.0 * d0;
      return slope;
    };
    slopes[0] = end_slope(widths[0], widths[1], secants[0], secants[1]);
    slopes[rows - 1] =
        end_slope(widths[rows - 2], widths[rows - 3], secants[rows - 2], secants[rows - 3]);
  }
  SpinProfile profile;
  profile.kind_ = Kind::table;
  profile.angles_.assign(rows, 0.0);
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    // ∫ of the cubic Hermite over the interval: h ((y_i + y_i+1)/2 + h (d_i − d_i+1)/12).
    const double h = widths[i];
    profile.angles_[i + 1] = profile.angles_[i] + h * (0.5 * (speeds[i] + speeds[i + 1]) +
                                                       h * (slopes[i] - slopes[i + 1]) / 12.0);
  }
  profile.final_speed_ = speeds.back();
  profile.duration_ = times.back();
  profile.times_ = std::move(times);
  profile.speeds_ = std::move(speeds);
  profile.slopes_ = std::move(slopes);
  profile.source_ = source;
  return profile;
}

SpinSample SpinProfile::at(double time) const {
  if (kind_ == Kind::spin_up) {
    const double omega = final_speed_, period = duration_;
    if (time >= period) {
      // θ(T_s) = ω_s T_s / 2, then the constant speed.
      return {omega * (0.5 * period + (time - period)), omega, 0.0};
    }
    const double k = 2.0 * std::numbers::pi / period;  // [rad/s]
    const double rate = omega / period;                // ω_s / T_s [rad/s²]
    return {rate * (0.5 * time * time + (std::cos(k * time) - 1.0) / (k * k)),
            rate * (time - std::sin(k * time) / k), rate * (1.0 - std::cos(k * time))};
  }
  const std::size_t last = times_.size() - 1;
  if (time >= times_[last]) {
    return {angles_[last] + speeds_[last] * (time - times_[last]), speeds_[last], 0.0};
  }
  // The interval [t_i, t_i+1) that holds `time` (t < 0 uses the first one's cubic).
  const auto upper = std::upper_bound(times_.begin(), times_.end(), time);
  const std::size_t i =
      upper == times_.begin() ? 0 : static_cast<std::size_t>(upper - times_.begin()) - 1;
  const double h = times_[i + 1] - times_[i];
  const double s = (time - times_[i]) / h;
  const double y0 = speeds_[i], y1 = speeds_[i + 1];
  const double m0 = h * slopes_[i], m1 = h * slopes_[i + 1];
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
  // Cubic Hermite basis, its derivative and its integral from 0 to s.
  const double speed = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 +
                       (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * m1;
  const double acceleration = ((6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 +
                               (-6 * s2 + 6 * s) * y1 + (3 * s2 - 2 * s) * m1) /
                              h;
  const double angle =
      angles_[i] + h * ((0.5 * s4 - s3 + s) * y0 + (0.25 * s4 - 2.0 / 3.0 * s3 + 0.5 * s2) * m0 +
                        (-0.5 * s4 + s3) * y1 + (0.25 * s4 - s3 / 3.0) * m1);
  return {angle, speed, acceleration};
}

}  // namespace rotorbeam
