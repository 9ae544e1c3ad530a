#include "rotorbeam/analysis/hover_sweep.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;  // [rad/deg]
}  // namespace

HoverSweep::HoverSweep(const Parameters& parameters, const DiscretizationOptions& discretization,
                       HoverSweepOptions options)
    : options_(std::move(options)) {
  if (options_.pitches_deg.empty())
    throw InputError("--pitch: empty; expected a collective pitch [deg] or a list of them");
  for (double pitch : options_.pitches_deg) {
    if (!(std::abs(pitch) < 90.0)) {
      throw InputError("--pitch " + fmt::format("{:g}", pitch) +
                       ": a collective pitch must lie strictly between -90 and 90 deg");
    }
  }
  if (!std::isfinite(options_.climb_speed))
    throw InputError("--climb: must be a finite climb speed [m/s]");
  if (const auto& speed = options_.angular_velocity;
      speed && !(*speed > 0.0 && std::isfinite(*speed)))
    throw InputError("--speed " + fmt::format("{:g}", *speed) +
                     ": must be a positive spin rate [rad/s]");
  if (!(parameters.air_density > 0.0))
    throw InputError("environment.air_density = 0: hover performance needs air");
  for (double pitch : options_.pitches_deg) {
    Parameters p = parameters;
    p.angle_of_attack = pitch * kDegree;
    systems_.push_back(make_discretization(p, discretization));
  }
}

// docs/model.md (D17), (D73).
HoverSweepPoint HoverSweep::evaluate(std::size_t index) const {
  const HubBeamSystem& system = *systems_[index];
  HoverSweepPoint point;
  point.pitch_deg = options_.pitches_deg[index];
  // The hover speed: the ω at which the thrust carries the weight m g.
  point.hover_angular_velocity = NAN;
  try {
    point.hover_angular_velocity = hover_angular_velocity(system);
  } catch (const RunError&) {
    // no speed lifts the weight at this pitch (e.g. zero or negative lift): NaN
  }
  point.angular_velocity = options_.angular_velocity.value_or(point.hover_angular_velocity);
  if (!std::isfinite(point.angular_velocity)) {
    throw RunError("pitch " + fmt::format("{:g}", point.pitch_deg) +
                   " deg: no spin rate lifts the weight; give --speed");
  }
  point.performance = hover_point(system, point.angular_velocity, options_.climb_speed);
  point.steady_climb_rate = NAN;
  try {
    point.steady_climb_rate = steady_climb_rate(system, point.angular_velocity);
  } catch (const RunError&) {
    // no steady climb within ±1000 m/s: NaN
  }
  return point;
}

std::vector<HoverSweepPoint> HoverSweep::run(
    const std::atomic<bool>* stop_requested,
    const std::function<void(std::size_t, std::size_t)>& progress) const {
  std::vector<HoverSweepPoint> points;
  for (std::size_t i = 0; i < size(); ++i) {
    if (stop_requested != nullptr && stop_requested->load()) break;
    if (progress) progress(i, size());
    points.push_back(evaluate(i));
  }
  return points;
}

}  // namespace rotorbeam
