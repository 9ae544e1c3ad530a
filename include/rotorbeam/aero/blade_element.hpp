#pragma once
// Blade-element aerodynamics with induced inflow inside the time simulation (docs/model.md
// §13, (D65)–(D68) and (D70)–(D72)): the exact inflow angle, lift ⊥ and drag ∥ to the relative
// wind, a polar behind polar.hpp, linear twist or a blade table's chord, twist and polars along
// the span (spanwise_sections.hpp, (D105)–(D107)), N_b identical blades, and the induced velocity
// from nothing, momentum theory for the whole disc (uniform) or BEMT per station. One final
// class per inflow kind (blade_element_inflow.cpp), chosen by make_blade_element: the
// evaluations do not ask which inflow they solve.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "rotorbeam/aero/aerodynamic_model.hpp"
#include "rotorbeam/aero/aerodynamics_factory.hpp"
#include "rotorbeam/aero/bemt.hpp"
#include "rotorbeam/aero/inflow_start.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/aero/spanwise_sections.hpp"

namespace rotorbeam {

/// What a uniform inflow solve keeps for the next one (StationLoadBuffers::memory), so that it
/// starts from a first-order prediction of v_i: its answer and the climb rate it was solved
/// at, the residual's slope at its last pass, per station (the buffers' spans) the lift's
/// rates W ∂ℓ/∂U_t and W ∂ℓ/∂U_p, and their sum against its speeds. Default: nothing kept yet.
struct UniformInflowMemory {
  bool valid = false;
  UniformInflow last;        ///< the last answer with its partials
  double climb_rate = 0.0;   ///< ḣ it was solved at [m/s]
  double pass_inflow = 0.0;  ///< v_i of its last pass [m/s]
  double pass_slope = 0.0;   ///< ∂g/∂v_i there [-] (g = v − v_i^momentum(T(v)), (D70))
  /// Σ_g W_g (∂ℓ/∂U_t U_t + ∂ℓ/∂U_p U_p) at its speeds [N]
  double lift_rate_sum = 0.0;
};

/// A blade's sections sampled once on a load grid (D105): c(x_g) [m] and α + α_tw(x_g) [rad]
/// at the stations x_g [m] they were sampled for. The time loop's workspace keeps them, so
/// that an evaluation only checks that the grid is the same (BladeElementAerodynamics::
/// sampled_sections). Sized once; NaN stations: not sampled yet.
struct GridSections {
  explicit GridSections(std::size_t size = 0)
      : stations(size, std::numeric_limits<double>::quiet_NaN()), chord(size), pitch(size) {}
  std::vector<double> stations, chord, pitch;
};

/// The caller's room for the per-station loads at the solved uniform inflow and their
/// derivatives by the inflow (scratch of the solve), each of the size of the load grid.
struct StationLoadBuffers {
  std::span<SectionLoads> loads;      ///< ℓ, d, f_n at U_p + v_i [N/m]
  std::span<SectionLoads> by_inflow;  ///< their ∂/∂v_i [N·s/m²]
  /// Optional, kept between solves for the prediction (UniformInflowMemory): the last solve's
  /// W_g ∂ℓ/∂U_t and W_g ∂ℓ/∂U_p per station [N·s/m], and its answer.
  std::span<double> lift_rate_tangential, lift_rate_vertical;
  UniformInflowMemory* memory = nullptr;
  /// Optional: the sections sampled on this grid (null: sampled per pass).
  const GridSections* sections = nullptr;
};

/// A blade element of chord c(x) at the section pitch α + α_tw(x) (D65), (D105), on the rotor of
/// hub radius r and blade length L (disc area π(r + L)²), with the inflow of options.inflow. The
/// physics of the section is here; make_blade_element builds the final class of that inflow
/// (blade_element_inflow.cpp), which implements the virtual evaluations below.
class BladeElementAerodynamics : public AerodynamicModel {
 public:
  std::string name() const override { return "blade-element"; }
  int num_blades() const override { return options_.num_blades; }

  /// loads() and load_derivatives() for one station of the time loop: `warm_start` is this
  /// station's slot of a per-station inflow solve (BEMT: the previous evaluation's φ, its
  /// speeds and sensitivities, inflow_start.hpp), updated on return; the other inflows
  /// ignore it. The answer does not depend on it beyond the solver's tolerance.
  virtual SectionLoads station_loads(double x, double tangential_speed, double vertical_speed,
                                     InflowStart& warm_start) const = 0;
  virtual SectionLoadDerivatives station_load_derivatives(double x, double tangential_speed,
                                                          double vertical_speed,
                                                          InflowStart& warm_start) const = 0;
  /// station_loads at every station at once: loads[g] at x_g = stations[g] [m], U_t =
  /// tangential[g] and U_p = vertical[g] + inflow [m/s], from and updating warm_starts[g]
  /// (each span of the grid's size). Equal to the calls one station at a time to round-off;
  /// vectorized over the stations with the linear polar (blade_element_grid.cpp), another
  /// polar, or root loss with BEMT, one station at a time. No allocation.
  virtual void loads_on_grid(const Eigen::Ref<const Eigen::VectorXd>& stations,
                             const Eigen::Ref<const Eigen::VectorXd>& tangential,
                             const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                             std::span<InflowStart> warm_starts,
                             std::span<SectionLoads> loads) const = 0;

  /// The disc's uniform inflow (D70) for sections at `stations` x_g [m] with quadrature
  /// weights W_g [m] and speeds U_t,g, U_p,g [m/s] (without inflow), hub climb rate ḣ [m/s],
  /// whatever options.inflow says; the solve may start from `warm_start` [m/s] (NaN: a cold
  /// start) or from `buffers.memory`'s prediction, its answer does not depend on either
  /// beyond 1e-12 m/s. When buffers.loads and buffers.by_inflow have the grid's size, the
  /// per-station loads at v_i are left in buffers.loads. No allocation.
  UniformInflow uniform_inflow(const Eigen::Ref<const Eigen::VectorXd>& stations,
                               const Eigen::Ref<const Eigen::VectorXd>& weights,
                               const Eigen::Ref<const Eigen::VectorXd>& tangential_speeds,
                               const Eigen::Ref<const Eigen::VectorXd>& vertical_speeds,
                               double climb_rate, double warm_start,
                               StationLoadBuffers buffers = {}) const;

  /// Everything about one station, for hover output: φ, v_i, α_e, C_L, C_D, F, f_z, f_t.
  struct StationState {
    double induced_velocity = 0.0;  ///< v_i [m/s] (the BEMT one; uniform: added by the caller)
    double inflow_angle = 0.0;      ///< φ [rad]
    double angle_of_attack = 0.0;   ///< α_e [rad]
    double lift_coefficient = 0.0;  ///< C_L [-]
    double drag_coefficient = 0.0;  ///< C_D [-]
    double loss_factor = 1.0;       ///< F [-]
    SectionLoads loads;             ///< f_z (lift), f_t (drag), f_n per blade [N/m]
  };
  virtual StationState station(double x, double tangential_speed, double vertical_speed) const = 0;

  /// The section at station x [m] from the root (D105): chord and pitch, and its polar, the
  /// rotor's or the blend of the neighbouring stations' (D106). Copyable; the polars it refers
  /// to are the model's.
  struct SectionGeometry {
    double chord = 0.0;             ///< c(x) [m]
    double pitch = 0.0;             ///< α + α_tw(x) [rad]
    const Polar* single = nullptr;  ///< the station's one polar; null: `blend`
    BlendedPolar blend;             ///< the two stations' polars blended in span (D106)
    const Polar& polar() const { return single ? *single : blend; }
  };
  /// Without sections: the constant chord, the linear twist and the rotor's polar. With them,
  /// linear in the span fraction x/L between stations (held at the ends outside 0…1).
  SectionGeometry section_geometry(double x) const {
    if (options_.sections.empty()) {
      return {chord_, pitch_ + options_.twist * x / length_, polar_.get(),
              BlendedPolar(*polar_, *polar_, 0.0)};
    }
    return interpolated_section(x);
  }
  double section_pitch(double x) const { return section_geometry(x).pitch; }  ///< [rad]
  double section_chord(double x) const { return section_geometry(x).chord; }  ///< [m]
  double rotor_radius() const { return hub_radius_ + length_; }               ///< R [m]
  double disc_area() const;                                                   ///< π R² [m²]
  const Polar& polar() const { return *polar_; }
  const BladeElementOptions& options() const { return options_; }

 protected:
  /// InputError for N_b < 1, |α + twist| ≥ 90° anywhere on the blade, ρ_f ≤ 0 with inflow,
  /// sections that validate() refuses or given with a linear twist too.
  BladeElementAerodynamics(double air_density, double chord, double pitch, double hub_radius,
                           double length, std::shared_ptr<const Polar> polar,
                           const BladeElementOptions& options);

  // --- One station (blade_element.cpp). A polar's or solve's RunError names the station.
  /// The loads (and their partials) of a section that solves no inflow of its own: (D65)–(D66)
  /// at U_p = `vertical_speed` (any uniform inflow in it).
  SectionLoads plain_station_loads(double x, double tangential_speed, double vertical_speed) const;
  SectionLoadDerivatives plain_station_load_derivatives(double x, double tangential_speed,
                                                        double vertical_speed) const;
  StationState plain_station(double x, double tangential_speed, double vertical_speed) const;
  /// The same with the station's BEMT inflow (D68), (D72), solved from `warm_start` (updated)
  /// or continued from a first Newton step taken by the chunked solve (`continued`; null: from
  /// the warm start's prediction). A station not turning forward (U_t ≤ 0) solves none.
  SectionLoads bemt_station_loads(double x, double tangential_speed, double vertical_speed,
                                  InflowStart& warm_start,
                                  const BemtNewtonState* continued = nullptr) const;
  SectionLoadDerivatives bemt_station_load_derivatives(double x, double tangential_speed,
                                                       double vertical_speed,
                                                       InflowStart& warm_start) const;
  StationState bemt_station(double x, double tangential_speed, double vertical_speed) const;

  /// With sections: `kept` sampled on `stations` (again only when they changed; no
  /// allocation when its size is the grid's), else null (the loops' inline constant chord and
  /// linear twist are cheaper than a copy).
  const GridSections* sampled_sections(const Eigen::Ref<const Eigen::VectorXd>& stations,
                                       GridSections& kept) const;
  // --- The grid (blade_element_grid.cpp): loads_on_grid without and with BEMT, with the
  // sections `sampled` on these stations (sampled_sections) or, null, sampled per chunk.
  void plain_grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                        const Eigen::Ref<const Eigen::VectorXd>& tangential,
                        const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                        std::span<SectionLoads> loads, const GridSections* sampled = nullptr) const;
  void bemt_grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                       const Eigen::Ref<const Eigen::VectorXd>& tangential,
                       const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                       std::span<InflowStart> warm_starts, std::span<SectionLoads> loads,
                       const GridSections* sampled = nullptr) const;

 private:
  /// section_geometry with sections: the stations' values interpolated (blade_element.cpp).
  SectionGeometry interpolated_section(double x) const;
  /// The chord c(x_i) [m] and pitch α + α_tw(x_i) [rad] at `lanes` stations x_i [m] (the
  /// vectorized loops', blade_element_grid.cpp).
  void sample_sections(const double* x, int lanes, double* chord, double* pitch) const;
  /// The BEMT problem of station x of geometry g at these section speeds (blade_element.cpp).
  BemtSection bemt_section(double x, const SectionGeometry& g, double tangential_speed,
                           double vertical_speed) const;
  BemtOptions bemt_options(const BemtSection& section) const;
  /// Loads and their partials in (U_t, U_p) at a given vertical speed seen by the section
  /// (U_p + v_i): (D65)–(D66) without any inflow solve.
  SectionLoads element(const SectionGeometry& g, double tangential_speed, double wind_speed,
                       SectionLoadDerivatives* derivatives, StationState* state) const;
  /// The loads and their derivatives by the wind speed w = U_p + v_i alone (the uniform
  /// inflow's Newton slope), for U_t > 0 without atan2 and hypot.
  SectionLoads element_by_wind(const SectionGeometry& g, double tangential_speed, double wind_speed,
                               SectionLoads& by_wind) const;
  /// The BEMT solve of the station from `warm_start` (updated) or from `continued`: φ [rad],
  /// the residual's partials at the last Newton iterate and the section values there
  /// (bemt.hpp).
  BemtAngle bemt_angle(double x, const SectionGeometry& g, double tangential_speed,
                       double vertical_speed, InflowStart& warm_start,
                       const BemtNewtonState* continued = nullptr) const;
  /// The loads at a given inflow angle φ [rad] (D65)–(D66), W = U_t/cos φ.
  SectionLoads element_at_angle(const SectionGeometry& g, double tangential_speed,
                                double inflow_angle) const;
  /// The same for chord c [m] from sin φ, cos φ [-] and the polar at θ − φ (a BEMT solve's
  /// last evaluation).
  SectionLoads element_at_angle(double chord, double tangential_speed, double sin_inflow_angle,
                                double cos_inflow_angle, const PolarCoefficients& c) const;

  /// One pass of the uniform inflow's Newton iteration (D70) at inflow v_i [m/s]: returns
  /// T(v_i) = N_b Σ W_g f_z,g [N] and sets slope = ∂T/∂v_i [N·s/m]; the loads and their ∂/∂v_i
  /// go to `buffers` when they have the grid's size.
  double thrust_pass(const Eigen::Ref<const Eigen::VectorXd>& stations,
                     const Eigen::Ref<const Eigen::VectorXd>& weights,
                     const Eigen::Ref<const Eigen::VectorXd>& tangential,
                     const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                     StationLoadBuffers buffers, double& slope) const;

  double air_density_;  ///< ρ_f [kg/m³]
  double chord_;        ///< c [m]
  double pitch_;        ///< α, the root's pitch (= the paper's angle of attack) [rad]
  double sin_pitch_, cos_pitch_;
  double hub_radius_;  ///< r [m]
  double length_;      ///< L [m]
  std::shared_ptr<const Polar> polar_;
  const LinearPolar* linear_polar_ = nullptr;  ///< polar_ when it is linear (inlined), else null
  BladeElementOptions options_;
  /// The sections' polars per station, nulls resolved to polar_ (empty: polar_ everywhere).
  std::vector<const Polar*> station_polars_;
  /// Whether the grid's loads and thrust_pass take the vectorized loops: the linear polar,
  /// φ not forced to 0, no root loss with BEMT and no polars per station
  /// (blade_element_grid.cpp). Set at construction.
  bool grid_vectorized_ = false;
};

/// The blade element with `options` (its inflow among them) and `polar` (null: the flat-plate
/// polar): ρ_f [kg/m³], chord c [m], root pitch α [rad], hub radius r [m], blade length L [m].
/// InputError as BladeElementAerodynamics' constructor.
std::unique_ptr<BladeElementAerodynamics> make_blade_element(double air_density, double chord,
                                                             double pitch, double hub_radius,
                                                             double length,
                                                             std::shared_ptr<const Polar> polar,
                                                             const BladeElementOptions& options);

}  // namespace rotorbeam
