#pragma once
// The equations of motion (D9)–(D11) of docs/model.md, written once for any spatial discretization
// that represents the beam by generalized coordinates c with
//   v(x_g) = Σ_k S_gk c_k   at the points x_g of a load-quadrature grid (weights W_g),
// a constant diagonal beam mass matrix M_cc, constant coupling vectors
//   m_c = ∫ρA φ_k dx,   s_c = ∫ρA (r + x) φ_k dx,
// and a constant stiffness operator K. Finite differences (§7) and assumed modes (§8) are
// both of this form; they differ only in S, W, M_cc, m_c, s_c and K, which the derived
// classes supply. With N_b identical blades deflecting alike (docs/model.md (D74); c is one
// blade's) the mass matrix
//   M = [ m              0                N_b cos α m_cᵀ ]
//       [ 0              M_θθ(c)         −N_b sin α s_cᵀ ]
//       [ N_b cos α m_c  −N_b sin α s_c   N_b M_cc       ],   m = m_H + N_b m_b,
// is an arrow matrix; it is solved in O(n) through the 2×2 Schur complement of M_cc. The beam
// rows are N_b times one blade's equations; internally they are kept divided by N_b.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <mutex>
#include <utility>

#include "rotorbeam/aero/aerodynamic_model.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/model/force_jacobian.hpp"

namespace rotorbeam {

class HubBeamSystem : public Dynamics {
 public:
  const Parameters& parameters() const override { return parameters_; }
  int num_beam_coordinates() const override { return num_coordinates_; }
  int num_blades() const override { return aerodynamics_->num_blades(); }
  const AerodynamicModel& aerodynamics() const { return *aerodynamics_; }

  /// Scratch vectors sized for this system, and the trim's sparse LU factorization.
  std::unique_ptr<DynamicsWorkspace> make_workspace() const override;
  void derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                  const Eigen::Ref<const Eigen::VectorXd>& input,
                  Eigen::Ref<Eigen::VectorXd> state_derivative,
                  DynamicsWorkspace& workspace) const override;
  void state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                      const Eigen::Ref<const Eigen::VectorXd>& input,
                      Eigen::Ref<Eigen::MatrixXd> jacobian,
                      DynamicsWorkspace& workspace) const override;
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& state,
                    Eigen::Ref<Eigen::MatrixXd> input_matrix,
                    DynamicsWorkspace& workspace) const override;
  void trim(double angular_velocity, double climb_rate, bool hold_height, TrimState& trim_state,
            DynamicsWorkspace& workspace) const override;
  /// ẋ of the driven hub (docs/model.md (D91)–(D92)): the spin acceleration θ̈ [rad/s²] is given,
  /// so the θ̇ row is θ̈, and ḧ, c̈ and the torque T_d [N·m] solve M q̈ = b + B_q u + e_θ T_d, the
  /// rows other than θ's first. Returns T_d, what the drive adds to the input's torque. O(n),
  /// no allocation.
  double driven_derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                           const Eigen::Ref<const Eigen::VectorXd>& input,
                           double angular_acceleration,
                           Eigen::Ref<Eigen::VectorXd> state_derivative,
                           DynamicsWorkspace& workspace) const;
  /// ∂f/∂x of driven_derivative (D93): θ̈ is a function of time alone, so the θ̇ row is zero and
  /// the other rows solve M's rows without θ's. No allocation.
  void driven_state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                             const Eigen::Ref<const Eigen::VectorXd>& input,
                             Eigen::Ref<Eigen::MatrixXd> jacobian,
                             DynamicsWorkspace& workspace) const;
  Eigen::VectorXd generalized_momentum(
      const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  double energy(const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  Eigen::VectorXd natural_frequencies() const override;
  Eigen::VectorXd integral_weights() const override {
    return integral_weights_.size() > 0
               ? integral_weights_
               : Eigen::VectorXd(beam_mass_ / parameters_.mass_per_length());
  }
  /// μ [s] of the structural damping C = μ K (docs/model.md (D87)); 0 without damping.
  double damping_factor() const { return damping_factor_; }
  double highest_frequency() const override;
  /// state_jacobian, and the same ∂f/∂x in the pieces of a structured Newton solver (the force
  /// Jacobian's local part, the inflow's rank-one part, the arrow M(q)); `parts` is resized
  /// (allocating once). O(n²), as state_jacobian (src/model/force_jacobian.cpp).
  void force_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                      const Eigen::Ref<const Eigen::VectorXd>& input,
                      Eigen::Ref<Eigen::MatrixXd> jacobian, ForceJacobian& parts,
                      DynamicsWorkspace& workspace) const;

  /// The dense, symmetric mass matrix M(q) in q = [h, θ, c] of the N_b-blade rotor (D74) (for
  /// tests and diagnostics only).
  Eigen::MatrixXd mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates) const;
  /// Solves M(q) a = rhs in O(n) through the arrow structure; a and rhs in q = [h, θ, c] (the
  /// beam rows of rhs are N_b blades' generalized forces, as M's).
  void solve_mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                         const Eigen::Ref<const Eigen::VectorXd>& rhs,
                         Eigen::Ref<Eigen::VectorXd> solution) const;
  /// The constant beam stiffness matrix K (dense).
  const Eigen::MatrixXd& stiffness_matrix() const { return stiffness_dense_; }
  /// The constant centrifugal stiffening K_G [kg·m]: the beam equations gain −θ̇² K_G c
  /// (docs/model.md (D60); zero when centrifugal stiffening is off).
  const Eigen::MatrixXd& centrifugal_stiffness_matrix() const { return centrifugal_stiffness_; }
  /// The symmetric K_J [kg·m] with cᵀ K_J c the discrete ∫N v'² dx of J(c) (D57), (D60); zero
  /// when centrifugal stiffening is off. For assumed modes K_J = K_G.
  const Eigen::MatrixXd& spin_tension_matrix() const { return spin_tension_; }
  /// Whether the beam carries the centrifugal tension θ̇² N(x) (docs/model.md §11).
  bool stiffened() const { return stiffened_; }
  /// The constant diagonal of the beam mass matrix M_cc.
  const Eigen::VectorXd& beam_mass_diagonal() const { return beam_mass_; }
  /// The load-quadrature grid x_g [m] and weights W_g [m] on which the air loads act.
  const Eigen::VectorXd& load_grid_points() const { return grid_points_; }
  const Eigen::VectorXd& load_grid_weights() const { return grid_weights_; }
  /// Generalized load of a distributed load p(x) [N/m] on the beam: ∫ p φ_k dx.
  virtual Eigen::VectorXd generalized_load(const std::function<double(double)>& load) const = 0;

 protected:
  HubBeamSystem(const Parameters& parameters, std::shared_ptr<const AerodynamicModel> aerodynamics);

  /// Called by the derived constructor once every constant below is set. Computes the
  /// constants derived from them, the fixed-hub natural frequencies included (one n × n
  /// eigenproblem, which the first trim and the run summary used to solve each).
  void finish_setup();

  // --- what a discretization supplies -------------------------------------------------
  /// grid_values_g = Σ_k S_gk coordinates_k
  virtual void sample_on_grid(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                              Eigen::Ref<Eigen::VectorXd> grid_values) const = 0;
  /// coordinates_k = Σ_g S_gk grid_values_g (the grid values already carry W_g)
  virtual void project_from_grid(const Eigen::Ref<const Eigen::VectorXd>& grid_values,
                                 Eigen::Ref<Eigen::VectorXd> coordinates) const = 0;
  /// result = K coordinates, without allocation
  virtual void apply_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                               Eigen::Ref<Eigen::VectorXd> result) const = 0;
  /// result = K_G coordinates and tension = K_J coordinates (D60), without allocation; called
  /// only when stiffened().
  virtual void apply_centrifugal_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                           Eigen::Ref<Eigen::VectorXd> result,
                                           Eigen::Ref<Eigen::VectorXd> tension) const = 0;
  /// The right-hand side's stiffening in one pass (D60): forces −= factor · K_G c, and returns
  /// cᵀ K_J c in tension_inertia [kg·m²] and cᵀ K_J ċ in tension_rate [kg·m²/s]. `scratch` has
  /// n entries. Without allocation, O(N) for finite differences; called only when stiffened().
  virtual void add_centrifugal_terms(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                     const Eigen::Ref<const Eigen::VectorXd>& velocities,
                                     double factor, Eigen::Ref<Eigen::VectorXd> forces,
                                     Eigen::Ref<Eigen::VectorXd> scratch, double& tension_inertia,
                                     double& tension_rate) const = 0;
  /// aᵀ K_J b [kg·m·(unit of a)(unit of b)], without allocation; called only when stiffened().
  virtual double spin_tension_form(const Eigen::Ref<const Eigen::VectorXd>& a,
                                   const Eigen::Ref<const Eigen::VectorXd>& b) const = 0;

  /// N(x) = ∫ₓᴸ ρA (r + s) ds [kg·m] of (D56), the tension per θ̇² at station x (also past L,
  /// where the finite differences' ghost half-cell needs it, with the tip's mass per length);
  /// with a table of properties the exact integral of its mass (D83).
  double tension_function(double x) const;

  Parameters parameters_;
  std::shared_ptr<const AerodynamicModel> aerodynamics_;
  /// highest_frequency(), formed at its first call (one dense eigenproblem, seconds at
  /// N = 1000; the step checks ask for it more than once); threads may share the system.
  mutable std::once_flag highest_frequency_once_;
  mutable double highest_frequency_ = 0.0;  ///< [rad/s]
  int num_coordinates_ = 0;
  Eigen::VectorXd grid_points_;            ///< x_g [m]
  Eigen::VectorXd grid_weights_;           ///< W_g [m]
  Eigen::VectorXd beam_mass_;              ///< diagonal of M_cc [kg]
  Eigen::VectorXd mass_coupling_;          ///< m_c = ∫ρA φ_k dx [kg]
  Eigen::VectorXd moment_coupling_;        ///< s_c = ∫ρA (r+x) φ_k dx [kg·m]
  double beam_rotary_inertia_ = 0;         ///< ∫ρA (r+x)² dx [kg·m²]
  Eigen::MatrixXd stiffness_dense_;        ///< K [N/m]
  Eigen::MatrixXd centrifugal_stiffness_;  ///< K_G [kg·m]: −θ̇² K_G c in b_c; zero when off
  Eigen::MatrixXd spin_tension_;           ///< K_J [kg·m]: J(c) gains −cᵀ K_J c; zero when off
  bool stiffened_ = false;                 ///< Parameters::centrifugal_stiffening
  double damping_factor_ = 0.0;            ///< μ = 2ζ/ω₁₀ [s] (D87), set by finish_setup
  /// ω_k of integral_weights() [m] when not M_cc/ρA (a table of properties); else empty.
  Eigen::VectorXd integral_weights_;
  Eigen::SparseMatrix<double> stiffness_sparse_;    ///< K, for the trim solve
  Eigen::SparseMatrix<double> centrifugal_sparse_;  ///< K_G, for the trim solve

 private:
  /// The scratch of derivative, state_jacobian, input_matrix and trim (hub_beam_system.cpp).
  class Workspace;
  /// `workspace` as this system's own; std::invalid_argument if another object made it.
  Workspace& own(DynamicsWorkspace& workspace) const;
  /// Makes state_jacobian on `workspace` also fill `parts` (nullptr: stop).
  void keep_jacobian_parts(DynamicsWorkspace& workspace, ForceJacobian* parts) const;

  /// Accelerations q̈ from the generalized forces b (already including B_q u).
  void accelerations(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                     const Eigen::Ref<const Eigen::VectorXd>& forces,
                     Eigen::Ref<Eigen::VectorXd> accelerations) const;
  /// The same with cᵀ K_J c [kg·m²] already known (0 when unstiffened).
  void accelerations(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                     double tension_inertia, const Eigen::Ref<const Eigen::VectorXd>& forces,
                     Eigen::Ref<Eigen::VectorXd> accelerations) const;
  /// The driven hub's solve (D91)–(D92) (hub_beam_mass.cpp): ḧ, c̈ into `accelerations` (θ̈
  /// given, copied to entry 1) from the forces b (with B_q u); returns the drive torque T_d
  /// [N·m]. O(n), no allocation.
  double driven_accelerations(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                              double tension_inertia,
                              const Eigen::Ref<const Eigen::VectorXd>& forces,
                              double angular_acceleration,
                              Eigen::Ref<Eigen::VectorXd> accelerations) const;
  /// state_jacobian, of the free hub or (driven) of driven_state_jacobian.
  void fill_state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                           const Eigen::Ref<const Eigen::VectorXd>& input,
                           Eigen::Ref<Eigen::MatrixXd> jacobian, Workspace& workspace,
                           bool driven) const;
  /// The air loads from the section speeds in the workspace (hub_beam_system.cpp).
  std::pair<double, double> air_loads(double climb_rate, Workspace& workspace) const;
  /// Aerodynamic loads on the grid and the forces of (D24) (b in M q̈ = b + B_q u). Leaves
  /// c in workspace.coordinates and S ċ in workspace.grid_velocity.
  void generalized_forces(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const Eigen::Ref<const Eigen::VectorXd>& input,
                          Eigen::Ref<Eigen::VectorXd> forces, Workspace& workspace) const;

  double sin_alpha_ = 0, cos_alpha_ = 0;
  double blades_ = 1.0;  ///< N_b, from the aerodynamic model, as a factor [-] (D74)
  /// Whether the air loads solve a disc-wide inflow, which the Jacobian differentiates (D71)
  bool uniform_inflow_ = false;
  double total_mass_ = 0;  ///< m_H + N_b m_b [kg]
  // Constant parts of the hub Schur complement: N_b Cᵀ M_cc⁻¹ C with C = [cos α m_c, −sin α s_c].
  double schur_hh_ = 0, schur_ht_ = 0, schur_tt_ = 0;
  Eigen::VectorXd height_border_;      ///< cos α m_c: one blade's row
  Eigen::VectorXd angle_border_;       ///< −sin α s_c: one blade's row
  Eigen::VectorXd hub_height_border_;  ///< N_b cos α m_c: the h row's
  Eigen::VectorXd hub_angle_border_;   ///< −N_b sin α s_c: the θ row's
};

}  // namespace rotorbeam
