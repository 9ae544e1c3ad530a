#include "rotorbeam/model/parameters.hpp"

#include <cmath>
#include <string>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {

void require_positive(double value, const char* key, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string(key) + " = " + format_number(value) + ": must be a positive " +
                     "number [" + unit + "]");
  }
}

void require_non_negative(double value, const char* key, const char* unit) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError(std::string(key) + " = " + format_number(value) +
                     ": must be zero or positive [" + unit + "]");
  }
}

}  // namespace

void Parameters::validate() const {
  require_positive(youngs_modulus, "beam.youngs_modulus", "Pa");
  require_positive(area_moment, "beam.area_moment", "m^4");
  require_positive(density, "beam.density", "kg/m^3");
  require_positive(area, "beam.area", "m^2");
  require_positive(length, "beam.length", "m");
  require_positive(chord, "beam.chord", "m");
  if (!std::isfinite(angle_of_attack) || std::abs(angle_of_attack) >= std::numbers::pi / 2) {
    throw InputError(
        "beam.alpha_deg = " + format_number(angle_of_attack * 180.0 / std::numbers::pi) +
        ": must lie strictly between -90 and 90 [deg]");
  }
  require_non_negative(hub_radius, "hub.radius", "m");
  require_positive(hub_mass, "hub.mass", "kg");
  require_positive(hub_inertia, "hub.inertia", "kg·m^2");
  require_non_negative(gravity, "environment.gravity", "m/s^2");
  require_non_negative(air_density, "environment.air_density", "kg/m^3");
  if (sections) sections->validate();
  if (!std::isfinite(damping_ratio) || damping_ratio < 0.0 || damping_ratio >= 1.0) {
    throw InputError("blade.damping_ratio = " + format_number(damping_ratio) +
                     ": must lie in [0, 1) (the first mode's fraction of critical damping) [-]");
  }
}

}  // namespace rotorbeam
