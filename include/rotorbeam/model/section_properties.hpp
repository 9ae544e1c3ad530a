#pragma once
// Blade properties along the span (docs/model.md (D81)): a table of stations, each a span
// fraction ξ = x/L from the root (0) to the tip (1), with the section's mass per length, its
// flatwise and edgewise bending stiffness, chord and twists, linear in ξ between the stations.
// The flatwise beam of §1 bends with EI_f alone; the edgewise stiffness and the structural twist
// are kept for the flap–lag model (they do not enter the flatwise equations). Physics code reads
// no files: io/section_properties_csv.hpp builds one from a CSV table.

#include <string>
#include <vector>

namespace rotorbeam {

struct SectionProperties {
  std::vector<double> span_fraction;       ///< ξ_i, 0 = root … 1 = tip, increasing [-]
  std::vector<double> mass_per_length;     ///< m_i [kg/m]
  std::vector<double> flatwise_stiffness;  ///< EI_f,i, bending perpendicular to the chord [N·m²]
  std::vector<double> edgewise_stiffness;  ///< EI_e,i, bending along the chord [N·m²]
  std::vector<double> chord;               ///< c_i [m]
  std::vector<double> twist;               ///< aerodynamic twist α_tw,i, on top of α [rad]
  /// The angle of the principal axes α_s,i [rad]; empty = the aerodynamic twist.
  std::vector<double> structural_twist;
  /// The polar per station (a path as given, for the blade-element model); empty = none.
  std::vector<std::string> polar_file;

  /// A uniform table (two stations) with m = ρA, EI_f = EI_e = EI, the chord c and no twist.
  static SectionProperties uniform(double mass_per_length, double bending_stiffness, double chord);

  std::size_t size() const { return span_fraction.size(); }
  /// Throws InputError naming the first column and station that is not physical: fewer than 2
  /// stations, columns of unequal length, ξ not 0 … 1 strictly increasing, m or EI ≤ 0, a chord
  /// ≤ 0, a value not finite.
  void validate() const;
  /// Whether every column but the span fraction has one value (a uniform blade).
  bool is_uniform() const;

  // Values at ξ, linear between the stations; outside [0, 1] the end value (constant).
  double mass_at(double xi) const;
  double flatwise_stiffness_at(double xi) const;
  double edgewise_stiffness_at(double xi) const;
  double chord_at(double xi) const;
  double twist_at(double xi) const;
  double structural_twist_at(double xi) const;

  // Exact integrals over [a, b] in ξ of the piecewise-linear (quadratic) integrands (a ≤ b;
  // outside [0, 1] the constant end values): (D82).
  double mass_integral(double a, double b) const;  ///< ∫ m dξ [kg/m]
  /// ∫ m(ξ) (offset + ξ) dξ [kg/m] (the tension's integrand with offset = r/L, (D83))
  double mass_moment_integral(double a, double b, double offset) const;
  double flatwise_stiffness_integral(double a, double b) const;  ///< ∫ EI_f dξ [N·m²]

 private:
  double interpolate(const std::vector<double>& column, double xi) const;
  /// ∫_a^b column(ξ) · (offset + slope_factor·ξ) dξ, exactly, per segment.
  double integrate(const std::vector<double>& column, double a, double b, double offset,
                   double slope_factor) const;
};

}  // namespace rotorbeam
