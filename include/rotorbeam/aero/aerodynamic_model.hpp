#pragma once
// Air loads per unit length on a blade section (docs/model.md (D15)): strip theory, quasi-steady.
// The structural code sees only AerodynamicModel, so another model (a polar table, an
// effective angle of attack with inflow) can replace the flat plate without touching it.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <string>

#include "rotorbeam/aero/inflow_start.hpp"

namespace rotorbeam {

struct Parameters;

/// The air-load models there are (aerodynamics.model in the configuration).
enum class AerodynamicsKind {
  flat_plate,     ///< the paper's §4 (docs/model.md (D15)–(D16))
  blade_element,  ///< blade elements with inflow (docs/model.md §13, blade_element.hpp)
};

/// Every AerodynamicsKind, in the order messages list them.
inline constexpr std::array kAerodynamicsKinds{AerodynamicsKind::flat_plate,
                                               AerodynamicsKind::blade_element};

/// "flat-plate" | "blade-element": the name in configurations, messages and files.
constexpr const char* to_string(AerodynamicsKind kind) {
  switch (kind) {
    case AerodynamicsKind::flat_plate:
      return "flat-plate";
    case AerodynamicsKind::blade_element:
      return "blade-element";
  }
  return "?";
}

/// Loads per unit length on the section at one spanwise station.
struct SectionLoads {
  double lift = 0.0;    ///< ℓ, along +e_z [N/m]
  double drag = 0.0;    ///< d, along −e_t [N/m]
  double normal = 0.0;  ///< f_n = ℓ cos α + d sin α, along the flap direction n [N/m]
};

/// Partial derivatives of the loads, needed by the controller's Jacobian.
struct SectionLoadDerivatives {
  SectionLoads by_tangential_speed;  ///< ∂/∂U_t [N·s/m^2]
  SectionLoads by_vertical_speed;    ///< ∂/∂U_p [N·s/m^2]
};

/// The uniform induced velocity of the disc at one evaluation (docs/model.md (D70)) and what
/// the state Jacobian needs to differentiate it implicitly (D71).
struct UniformInflow {
  double induced_velocity = 0.0;  ///< v_i [m/s], down positive, added to every section's U_p
  double thrust = 0.0;            ///< T(v_i) = N_b Σ W_g f_z,g [N]
  double by_thrust = 0.0;       ///< ∂v_i/∂T of momentum theory [m/(N·s)]; may be +∞ (T = 0)
  double by_climb_speed = 0.0;  ///< ∂v_i/∂V_c of momentum theory [-]
  double thrust_by_inflow = 0.0;  ///< ∂T/∂v_i of the blade elements [N·s/m]
  /// Whether the per-station loads at v_i were written to the caller's buffer (the caller then
  /// need not evaluate them again).
  bool loads_given = false;
  int passes = 0;  ///< passes over the stations (blade-element thrust sums) this solve took
};

/// What a uniform inflow solve keeps for the next one in the caller's workspace
/// (StationLoadBuffers::memory), so that it starts from a first-order prediction of v_i: its
/// answer and the climb rate it was solved at, the residual's slope at its last pass, per
/// station (the buffers' spans) the lift's rates W ∂ℓ/∂U_t and W ∂ℓ/∂U_p, and their sum
/// against its speeds. Default: nothing kept yet.
struct UniformInflowMemory {
  bool valid = false;
  UniformInflow last;        ///< the last answer with its partials
  double climb_rate = 0.0;   ///< ḣ it was solved at [m/s]
  double pass_inflow = 0.0;  ///< v_i of its last pass [m/s]
  double pass_slope = 0.0;   ///< ∂g/∂v_i there [-] (g = v − v_i^momentum(T(v)), (D70))
  /// Σ_g W_g (∂ℓ/∂U_t U_t + ∂ℓ/∂U_p U_p) at its speeds [N]
  double lift_rate_sum = 0.0;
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
};

class AerodynamicModel {
 public:
  virtual ~AerodynamicModel() = default;
  /// Loads at station x [m] from the root for a section moving at tangential speed
  /// U_t [m/s] (direction of rotation) and vertical speed U_p [m/s] (up positive).
  virtual SectionLoads loads(double x, double tangential_speed, double vertical_speed) const = 0;
  virtual SectionLoadDerivatives load_derivatives(double x, double tangential_speed,
                                                  double vertical_speed) const = 0;
  virtual std::string name() const = 0;

  /// N_b: the hub carries N_b times one blade's lift and drag moment (the flat plate: 1).
  virtual int num_blades() const { return 1; }
  /// loads() and load_derivatives() for the time loop: `warm_start` is this station's slot in
  /// the caller's workspace, the start of a model that solves an inflow per station (BEMT: the
  /// previous evaluation's φ, its speeds and sensitivities, inflow_start.hpp; default: none),
  /// updated on return. The answer does not depend on it beyond the solver's tolerance. The
  /// default ignores it.
  virtual SectionLoads station_loads(double x, double tangential_speed, double vertical_speed,
                                     InflowStart& /*warm_start*/) const {
    return loads(x, tangential_speed, vertical_speed);
  }
  virtual SectionLoadDerivatives station_load_derivatives(double x, double tangential_speed,
                                                          double vertical_speed,
                                                          InflowStart& /*warm_start*/) const {
    return load_derivatives(x, tangential_speed, vertical_speed);
  }

  /// station_loads at every station of the load grid at once (the time loop's call): loads[g]
  /// at x_g = stations[g] [m], U_t = tangential[g] and U_p = vertical[g] + inflow [m/s], from
  /// and updating warm_starts[g] (each span of the grid's size). Equal to the calls one station
  /// at a time to round-off; the default makes them, the blade element evaluates the stations
  /// together (vectorized). No allocation.
  virtual void grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                          const Eigen::Ref<const Eigen::VectorXd>& tangential,
                          const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                          std::span<InflowStart> warm_starts, std::span<SectionLoads> loads) const {
    for (Eigen::Index g = 0; g < stations.size(); ++g) {
      const auto k = static_cast<std::size_t>(g);
      loads[k] = station_loads(stations[g], tangential[g], vertical[g] + inflow, warm_starts[k]);
    }
  }

  /// Whether the loads need a rotor-level induced velocity solved first (uniform_inflow);
  /// then loads() are called with U_p + v_i.
  virtual bool has_uniform_inflow() const { return false; }
  /// The disc's uniform inflow for sections at `stations` x_g [m] with quadrature weights W_g
  /// [m] and speeds U_t,g, U_p,g [m/s] (without inflow), hub climb rate ḣ [m/s]; the solve
  /// may start from `warm_start` [m/s] (NaN: a cold start), its answer does not depend on it
  /// beyond 1e-12 m/s. With buffers (non-empty spans) it may also return the per-station
  /// loads at v_i in them (UniformInflow::loads_given). No allocation. The default: none.
  virtual UniformInflow uniform_inflow(const Eigen::Ref<const Eigen::VectorXd>& /*stations*/,
                                       const Eigen::Ref<const Eigen::VectorXd>& /*weights*/,
                                       const Eigen::Ref<const Eigen::VectorXd>& /*tangential*/,
                                       const Eigen::Ref<const Eigen::VectorXd>& /*vertical*/,
                                       double /*climb_rate*/, double /*warm_start*/,
                                       StationLoadBuffers /*buffers*/) const {
    return {};
  }
  UniformInflow uniform_inflow(const Eigen::Ref<const Eigen::VectorXd>& stations,
                               const Eigen::Ref<const Eigen::VectorXd>& weights,
                               const Eigen::Ref<const Eigen::VectorXd>& tangential,
                               const Eigen::Ref<const Eigen::VectorXd>& vertical, double climb_rate,
                               double warm_start) const {
    return uniform_inflow(stations, weights, tangential, vertical, climb_rate, warm_start, {});
  }
};

/// The paper's flat plate (D15)–(D16): C_L = 2π α, C_D = 1.28 sin α, U² = U_t² + U_p²,
///   ℓ = ½ ρ_f c U² C_L,   d = ½ ρ_f c U² C_D sin α,   f_n = ℓ cos α + d sin α.
/// Valid for small α (≤ 5°); the drag acting is 1.28 sin²α (no profile drag), and any
/// vertical speed, up or down, adds lift.
class FlatPlateAerodynamics final : public AerodynamicModel {
 public:
  FlatPlateAerodynamics(double air_density, double chord, double angle_of_attack);
  SectionLoads loads(double x, double tangential_speed, double vertical_speed) const override;
  SectionLoadDerivatives load_derivatives(double x, double tangential_speed,
                                          double vertical_speed) const override;
  std::string name() const override { return to_string(AerodynamicsKind::flat_plate); }

  double lift_coefficient() const { return lift_coefficient_; }  ///< C_L [-]
  double drag_coefficient() const { return drag_coefficient_; }  ///< C_D [-]

 private:
  double lift_per_speed_squared_;    ///< ½ ρ_f c C_L [kg/m^2]
  double drag_per_speed_squared_;    ///< ½ ρ_f c C_D sin α [kg/m^2]
  double normal_per_speed_squared_;  ///< ½ ρ_f c (C_L cos α + C_D sin²α) [kg/m^2]
  double lift_coefficient_;
  double drag_coefficient_;
};

/// The model of that kind for `parameters`.
std::unique_ptr<AerodynamicModel> make_aerodynamic_model(AerodynamicsKind kind,
                                                         const Parameters& parameters);

}  // namespace rotorbeam
