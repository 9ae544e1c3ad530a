#pragma once
// The one interface between the beam (model/) and the rotor's air loads (aero/): strip theory,
// quasi-steady (docs/model.md (D15), §13). The beam hands over the section speeds on its
// load grid; the model returns the loads per unit length there, the uniform inflow with what
// the state Jacobian needs of it (D70)–(D71), and the loads' partials by the speeds. How the
// induced velocity is found (none, momentum theory for the disc, BEMT per station) is fixed
// when the model is built (aerodynamics_factory.hpp); what its solvers keep between
// evaluations lives in an AeroWorkspace the model makes, which the beam holds unopened.

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>

namespace rotorbeam {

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
/// the state Jacobian needs to differentiate it implicitly (D71). All zero for a model
/// without one.
struct UniformInflow {
  double induced_velocity = 0.0;  ///< v_i [m/s], down positive, added to every section's U_p
  double thrust = 0.0;            ///< T(v_i) = N_b Σ W_g f_z,g [N]
  double by_thrust = 0.0;       ///< ∂v_i/∂T of momentum theory [m/(N·s)]; may be +∞ (T = 0)
  double by_climb_speed = 0.0;  ///< ∂v_i/∂V_c of momentum theory [-]
  double thrust_by_inflow = 0.0;  ///< ∂T/∂v_i of the blade elements [N·s/m]
  int passes = 0;  ///< passes over the stations (blade-element thrust sums) this solve took
};

/// The section speeds on the load grid at one evaluation, each of the grid's size.
struct GridSpeeds {
  Eigen::Ref<const Eigen::VectorXd> stations;    ///< x_g, from the blade root [m]
  Eigen::Ref<const Eigen::VectorXd> weights;     ///< quadrature weights W_g [m]
  Eigen::Ref<const Eigen::VectorXd> tangential;  ///< U_t,g, in the direction of rotation [m/s]
  Eigen::Ref<const Eigen::VectorXd> vertical;    ///< U_p,g, up positive, without v_i [m/s]
  double climb_rate = 0.0;                       ///< ḣ of the hub [m/s]
};

class AerodynamicModel;

/// What a model's inflow solvers keep between evaluations on one load grid (warm starts,
/// the last answer), opaque to its holder. Made by AerodynamicModel::make_workspace for a
/// grid size; usable only with that model. The answers do not depend on it beyond the
/// solvers' tolerances.
class AeroWorkspace {
 public:
  AeroWorkspace(const AerodynamicModel& owner, Eigen::Index grid_size)
      : owner_(&owner), grid_size_(grid_size) {}
  virtual ~AeroWorkspace() = default;
  AeroWorkspace(const AeroWorkspace&) = delete;
  AeroWorkspace& operator=(const AeroWorkspace&) = delete;
  const AerodynamicModel& owner() const { return *owner_; }
  Eigen::Index grid_size() const { return grid_size_; }  ///< stations [-]

 private:
  const AerodynamicModel* owner_;
  Eigen::Index grid_size_;
};

class AerodynamicModel {
 public:
  virtual ~AerodynamicModel() = default;
  virtual std::string name() const = 0;
  /// N_b: the hub carries N_b times one blade's lift and drag moment (the flat plate: 1).
  virtual int num_blades() const { return 1; }

  /// Loads at station x [m] from the root for a section moving at tangential speed
  /// U_t [m/s] (direction of rotation) and vertical speed U_p [m/s] (up positive, any
  /// uniform inflow already added), one station alone: a per-station inflow is solved from
  /// a cold start.
  virtual SectionLoads loads(double x, double tangential_speed, double vertical_speed) const = 0;
  virtual SectionLoadDerivatives load_derivatives(double x, double tangential_speed,
                                                  double vertical_speed) const = 0;

  /// Whether the loads need a disc-wide induced velocity solved from the whole grid (D70):
  /// then grid_loads returns it with its partials and the Jacobian carries its implicit
  /// term (D71). Fixed at construction.
  virtual bool has_uniform_inflow() const { return false; }
  /// The room of the inflow solvers for a load grid of `grid_size` stations.
  virtual std::unique_ptr<AeroWorkspace> make_workspace(Eigen::Index grid_size) const;
  /// The time loop's call: solves the inflow (the uniform one, or per station) from what
  /// `workspace` keeps, updates it, and writes the loads at every station x_g to loads[g]
  /// [N/m]; returns the uniform inflow (zero without one). `loads` has the grid's size.
  /// The answer does not depend on the workspace beyond the solvers' tolerances. No
  /// allocation.
  virtual UniformInflow grid_loads(const GridSpeeds& speeds, AeroWorkspace& workspace,
                                   std::span<SectionLoads> loads) const;
  /// The loads' partials by U_t and U_p at every station [N·s/m²], at the speeds with
  /// `inflow` v_i [m/s] (the last grid_loads' uniform inflow, else 0) added to U_p; a
  /// per-station inflow is differentiated implicitly (D72). No allocation.
  virtual void grid_load_derivatives(const GridSpeeds& speeds, double inflow,
                                     AeroWorkspace& workspace,
                                     std::span<SectionLoadDerivatives> derivatives) const;

 protected:
  /// std::invalid_argument unless `workspace` was made by this model for `speeds`' grid.
  void check_workspace(const AeroWorkspace& workspace, const GridSpeeds& speeds,
                       std::size_t outputs) const;
};

}  // namespace rotorbeam
