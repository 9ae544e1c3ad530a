#include "rotorbeam/model/section_properties.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

SectionProperties SectionProperties::uniform(double mass_per_length, double bending_stiffness,
                                             double chord) {
  SectionProperties p;
  p.span_fraction = {0.0, 1.0};
  p.mass_per_length = {mass_per_length, mass_per_length};
  p.flatwise_stiffness = {bending_stiffness, bending_stiffness};
  p.edgewise_stiffness = {bending_stiffness, bending_stiffness};
  p.chord = {chord, chord};
  p.twist = {0.0, 0.0};
  return p;
}

namespace {

constexpr double kSmallest = 1e-30, kLargest = 1e30;

void require_column(const std::vector<double>& column, std::size_t size, const char* name,
                    bool positive) {
  if (column.size() != size) {
    throw InputError(std::string("blade properties: the column ") + name + " has " +
                     std::to_string(column.size()) + " values for " + std::to_string(size) +
                     " stations");
  }
  for (std::size_t i = 0; i < size; ++i) {
    const double value = column[i];
    if (!std::isfinite(value) || (positive && value <= 0.0)) {
      throw InputError(std::string("blade properties: station ") + std::to_string(i + 1) + ", " +
                       name + " = " + format_number(value) +
                       (positive ? ": must be a positive number" : ": must be a finite number"));
    }
    // SI values of a blade lie far inside this; outside it products overflow or underflow.
    if (positive && (value < kSmallest || value > kLargest)) {
      throw InputError(std::string("blade properties: station ") + std::to_string(i + 1) + ", " +
                       name + " = " + format_number(value) +
                       ": outside [1e-30, 1e30]; check the units (SI)");
    }
  }
}

}  // namespace

void SectionProperties::validate() const {
  const std::size_t n = span_fraction.size();
  if (n < 2) {
    throw InputError("blade properties: " + std::to_string(n) +
                     " stations; need at least 2 (the root, span fraction 0, and the tip, 1)");
  }
  require_column(span_fraction, n, "span_fraction", false);
  if (span_fraction.front() != 0.0 || span_fraction.back() != 1.0) {
    throw InputError("blade properties: span_fraction runs from " +
                     format_number(span_fraction.front()) + " to " +
                     format_number(span_fraction.back()) + "; must start at 0 and end at 1");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(span_fraction[i] > span_fraction[i - 1])) {
      throw InputError("blade properties: station " + std::to_string(i + 1) +
                       ", span_fraction = " + format_number(span_fraction[i]) +
                       ": must be larger than the previous station's " +
                       format_number(span_fraction[i - 1]));
    }
  }
  require_column(mass_per_length, n, "mass_per_length", true);
  require_column(flatwise_stiffness, n, "flatwise_stiffness", true);
  require_column(edgewise_stiffness, n, "edgewise_stiffness", true);
  require_column(chord, n, "chord", true);
  require_column(twist, n, "twist", false);
  if (!structural_twist.empty()) require_column(structural_twist, n, "structural_twist", false);
  if (!polar_file.empty() && polar_file.size() != n) {
    throw InputError("blade properties: " + std::to_string(polar_file.size()) +
                     " polar files for " + std::to_string(n) + " stations");
  }
}

bool SectionProperties::is_uniform() const {
  const auto constant = [](const std::vector<double>& column) {
    return std::all_of(column.begin(), column.end(), [&](double v) { return v == column[0]; });
  };
  return constant(mass_per_length) && constant(flatwise_stiffness) &&
         constant(edgewise_stiffness) && constant(chord) && constant(twist) &&
         constant(structural_twist);
}

double SectionProperties::interpolate(const std::vector<double>& column, double xi) const {
  if (xi <= span_fraction.front()) return column.front();
  if (xi >= span_fraction.back()) return column.back();
  const auto upper = std::upper_bound(span_fraction.begin(), span_fraction.end(), xi);
  const auto i = static_cast<std::size_t>(upper - span_fraction.begin());  // 1 ≤ i < n
  const double x0 = span_fraction[i - 1], x1 = span_fraction[i];
  const double f = (xi - x0) / (x1 - x0);
  return (1.0 - f) * column[i - 1] + f * column[i];  // positive where both ends are
}

double SectionProperties::mass_at(double xi) const { return interpolate(mass_per_length, xi); }
double SectionProperties::flatwise_stiffness_at(double xi) const {
  return interpolate(flatwise_stiffness, xi);
}
double SectionProperties::edgewise_stiffness_at(double xi) const {
  return interpolate(edgewise_stiffness, xi);
}
double SectionProperties::chord_at(double xi) const { return interpolate(chord, xi); }
double SectionProperties::twist_at(double xi) const { return interpolate(twist, xi); }
double SectionProperties::structural_twist_at(double xi) const {
  return structural_twist.empty() ? twist_at(xi) : interpolate(structural_twist, xi);
}

// On each piece [p, q] of [a, b] between stations (and the constant extensions past the ends)
// the integrand column(ξ)(offset + slope_factor ξ) is a quadratic: the 2-point Gauss–Legendre
// rule integrates it exactly (D82).
double SectionProperties::integrate(const std::vector<double>& column, double a, double b,
                                    double offset, double slope_factor) const {
  if (!(b > a)) return 0.0;
  constexpr double kNode = 0.57735026918962576451;  // 1/√3
  double sum = 0.0;
  const auto piece = [&](double p, double q) {
    if (!(q > p)) return;
    const double middle = 0.5 * (p + q), half = 0.5 * (q - p);
    for (const double t : {middle - half * kNode, middle + half * kNode}) {
      // t lies strictly inside the piece, so on the piece's own segment.
      sum += half * interpolate(column, t) * (offset + slope_factor * t);
    }
  };
  double start = a;
  for (const double station : span_fraction) {
    if (station <= start) continue;
    if (station >= b) break;
    piece(start, station);
    start = station;
  }
  piece(start, b);
  return sum;
}

double SectionProperties::mass_integral(double a, double b) const {
  return integrate(mass_per_length, a, b, 1.0, 0.0);
}
double SectionProperties::mass_moment_integral(double a, double b, double offset) const {
  return integrate(mass_per_length, a, b, offset, 1.0);
}
double SectionProperties::flatwise_stiffness_integral(double a, double b) const {
  return integrate(flatwise_stiffness, a, b, 1.0, 0.0);
}

}  // namespace rotorbeam
