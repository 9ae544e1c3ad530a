#include "rotorbeam/aero/aerodynamics_factory.hpp"

#include <stdexcept>

#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/aero/flat_plate.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

std::shared_ptr<const Polar> default_polar() {
  using P = DefaultLinearPolar;
  static const std::shared_ptr<const Polar> polar = std::make_shared<LinearPolar>(
      P::lift_slope, P::zero_lift_angle, P::drag0, P::drag1, P::drag2);
  return polar;
}

std::unique_ptr<AerodynamicModel> make_aerodynamic_model(AerodynamicsKind kind,
                                                         const AeroRotor& rotor,
                                                         const BladeElementOptions& options,
                                                         std::shared_ptr<const Polar> polar) {
  switch (kind) {
    case AerodynamicsKind::flat_plate:
      if (!options.sections.empty()) {
        throw InputError(
            "aerodynamics.model = \"flat-plate\" has one chord (beam.chord); a blade with "
            "sections along the span needs aerodynamics.model = \"blade-element\"");
      }
      return std::make_unique<FlatPlateAerodynamics>(rotor.air_density, rotor.chord, rotor.pitch);
    case AerodynamicsKind::blade_element:
      return make_blade_element(rotor.air_density, rotor.chord, rotor.pitch, rotor.hub_radius,
                                rotor.length, std::move(polar), options);
  }
  throw std::invalid_argument("make_aerodynamic_model: not an AerodynamicsKind");
}

}  // namespace rotorbeam
