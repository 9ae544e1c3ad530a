#pragma once
// A real blade's aerodynamic sections along the span (docs/model.md (D105)–(D107)): chord,
// twist and optionally a polar at stations given as fractions of the blade length from the
// root, piecewise linear between them, the neighbouring polars blended linearly in span. The
// blade element (blade_element.hpp) takes them through BladeElementOptions::sections; empty
// sections are the uniform blade of docs/model.md §13 (constant chord, linear twist).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rotorbeam/aero/polar.hpp"

namespace rotorbeam {

/// The sections at the stations of a blade table, one entry per station in each vector.
struct SpanwiseSections {
  /// s_k = x_k / L [-]: strictly increasing, the first 0 (the root), the last 1 (the tip)
  std::vector<double> span_fraction;
  std::vector<double> chord;  ///< c_k [m], > 0
  /// α_tw,k [rad], the section's pitch above the root pitch α (the sign of rotor.twist_deg)
  std::vector<double> twist;
  /// Empty: every station has the rotor's one polar. Else one per station (null: the
  /// rotor's polar), blended linearly in span between stations (D106).
  std::vector<std::shared_ptr<const Polar>> polars;

  bool empty() const { return span_fraction.empty(); }
  std::size_t size() const { return span_fraction.size(); }
};

/// InputError naming the first fault: fewer than 2 stations, vectors of unequal lengths, a
/// span fraction not finite, not increasing, not starting at 0 or not ending at 1, a chord
/// ≤ 0 or not finite, a twist not finite. `what` starts the message (e.g. the file's name).
void validate(const SpanwiseSections& sections, const std::string& what = "spanwise sections");

/// The lift and drag of a section between two stations: C = (1 − w) C_inner(α_e) +
/// w C_outer(α_e), slopes likewise (D106), w ∈ [0, 1] the span weight of the outer station.
/// Holds references only (built on the stack per evaluation): both polars must outlive it.
class BlendedPolar final : public Polar {
 public:
  BlendedPolar(const Polar& inner, const Polar& outer, double outer_weight)
      : inner_(&inner), outer_(&outer), outer_weight_(outer_weight) {}
  PolarCoefficients coefficients(double angle_of_attack) const override;
  /// Where both polars give values.
  AngleRange angle_range() const override;
  std::string name() const override;
  bool smooth() const override { return inner_->smooth() && outer_->smooth(); }

 private:
  const Polar* inner_;
  const Polar* outer_;
  double outer_weight_;  ///< w [-]
};

}  // namespace rotorbeam
