#include "rotorbeam/aero/spanwise_sections.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

void validate(const SpanwiseSections& s, const std::string& what) {
  const std::size_t n = s.span_fraction.size();
  const auto fail = [&](const std::string& message) { throw InputError(what + ": " + message); };
  if (n < 2) {
    fail(std::to_string(n) + " station(s): a blade table needs at least 2 (root and tip)");
  }
  const auto check_size = [&](std::size_t size, const char* name) {
    if (size != n) {
      fail(std::string(name) + " has " + std::to_string(size) + " entries, span_fraction " +
           std::to_string(n) + " (one per station)");
    }
  };
  check_size(s.chord.size(), "chord");
  check_size(s.twist.size(), "twist");
  if (!s.polars.empty()) check_size(s.polars.size(), "polars");
  for (std::size_t k = 0; k < n; ++k) {
    const std::string station = "station " + std::to_string(k + 1) + " of " + std::to_string(n);
    const double f = s.span_fraction[k];
    if (!std::isfinite(f))
      fail(station + ": span_fraction = " + format_precise(f) + " is not finite");
    if (k > 0 && !(f > s.span_fraction[k - 1])) {
      fail(station + ": span_fraction = " + format_precise(f) + " does not increase (the station " +
           "before has " + format_precise(s.span_fraction[k - 1]) + ")");
    }
    if (!(std::isfinite(s.chord[k]) && s.chord[k] > 0.0)) {
      fail(station + ": chord = " + format_precise(s.chord[k]) + " m must be finite and > 0");
    }
    if (!std::isfinite(s.twist[k])) {
      fail(station + ": twist = " + format_precise(s.twist[k]) + " rad is not finite");
    }
  }
  if (s.span_fraction.front() != 0.0) {
    fail("the first span_fraction is " + format_precise(s.span_fraction.front()) +
         ", not 0 (the root)");
  }
  if (s.span_fraction.back() != 1.0) {
    fail("the last span_fraction is " + format_precise(s.span_fraction.back()) +
         ", not 1 (the tip)");
  }
}

PolarCoefficients BlendedPolar::coefficients(double angle_of_attack) const {
  const PolarCoefficients a = inner_->coefficients(angle_of_attack);
  const PolarCoefficients b = outer_->coefficients(angle_of_attack);
  const double w = outer_weight_, v = 1.0 - outer_weight_;
  return {v * a.lift + w * b.lift, v * a.drag + w * b.drag, v * a.lift_slope + w * b.lift_slope,
          v * a.drag_slope + w * b.drag_slope};
}

AngleRange BlendedPolar::angle_range() const {
  const AngleRange a = inner_->angle_range(), b = outer_->angle_range();
  return {std::max(a.lowest, b.lowest), std::min(a.highest, b.highest)};
}

std::string BlendedPolar::name() const {
  return inner_->name() + " and " + outer_->name() + " blended (" + format_number(outer_weight_) +
         " of the latter)";
}

}  // namespace rotorbeam
