#pragma once
// Physical parameters of the hub–beam–air system (docs/model.md §1, §5). SI units throughout;
// angles in radians. Immutable once validated: a discretization copies them.

#include <memory>
#include <numbers>

#include "rotorbeam/model/section_properties.hpp"

namespace rotorbeam {

/// The physical system. Defaults: Table 1 of the paper, and docs/model.md §5 for the hub
/// (the paper gives no hub mass or inertia); the same as the configuration's (key table).
struct Parameters {
  // Beam: a 25 mm × 3.9 mm steel strip.
  double youngs_modulus = 2.1e11;   ///< E [Pa]
  double area_moment = 1.2358e-10;  ///< I, flapwise second moment of area [m^4]
  double density = 7860.0;          ///< ρ [kg/m^3]
  double area = 9.75e-5;            ///< A, cross-section area [m^2]
  double length = 1.0;              ///< L [m]
  double chord = 0.025;             ///< c [m]
  double angle_of_attack = 5.0 * std::numbers::pi / 180.0;  ///< α, pitch of the section [rad]

  // Hub.
  double hub_radius = 0.1;     ///< r, radius at which the beam is clamped [m]
  double hub_mass = 1.0;       ///< m_H [kg]
  double hub_inertia = 0.005;  ///< I_H, about the vertical axis [kg·m^2]

  // Environment.
  double gravity = 9.81;       ///< g [m/s^2]
  double air_density = 1.184;  ///< ρ_f [kg/m^3]

  // Physics beyond the paper (docs/model.md §11); on by default, as in a configuration
  // (beam.centrifugal_stiffening); the paper's model (preset "paper") sets it false.
  bool centrifugal_stiffening = true;  ///< the tension θ̇² N(x) that stiffens the spinning beam

  /// The blade's properties along the span (docs/model.md (D81)); null = the uniform beam
  /// of the keys above (ρA = density · area, EI = E · I), the paper's. With a table, ρ, A, E and
  /// I are not used.
  std::shared_ptr<const SectionProperties> sections;
  /// ζ, stiffness-proportional structural damping C = μ K, μ = 2ζ/ω₁₀ at the first
  /// non-rotating clamped mode (docs/model.md (D87)); 0 = none, the paper's [-].
  double damping_ratio = 0.0;

  /// EI [N·m^2]; with a table its span mean ∫EI_f dξ.
  double bending_stiffness() const {
    return sections ? sections->flatwise_stiffness_integral(0.0, 1.0)
                    : youngs_modulus * area_moment;
  }
  /// ρA [kg/m]; with a table the mean mass per length ∫m dξ (so that m_b = ρA L).
  double mass_per_length() const {
    return sections ? sections->mass_integral(0.0, 1.0) : density * area;
  }
  double beam_mass() const { return mass_per_length() * length; }  ///< m_b [kg]
  /// m_H + m_b, the hub and one blade [kg]; with N_b blades the rotor's is Dynamics::total_mass().
  double total_mass() const { return hub_mass + beam_mass(); }

  /// Throws InputError naming the first parameter that is not physical.
  void validate() const;
};

}  // namespace rotorbeam
