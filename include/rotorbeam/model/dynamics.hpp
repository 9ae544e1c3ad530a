#pragma once
// The one interface that integrators and controllers see (docs/model.md (D42)): a state vector
//   x = [h, ḣ, θ, θ̇, c_1, ċ_1, …, c_n, ċ_n]
// where c_k are the beam's generalized coordinates (nodal deflections v_2..v_N for finite
// differences, modal amplitudes η_1..η_n for assumed modes), an input u = [F, T] (vertical
// hub force [N], hub torque [N·m]), and ẋ = f(x, u). Which discretization lies behind it
// is nobody else's business.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "rotorbeam/model/parameters.hpp"

namespace rotorbeam {

/// The spatial discretization behind a Dynamics: finite differences (docs/model.md §7) or
/// assumed modes (§8).
enum class DiscretizationMethod { finite_difference, assumed_modes };

/// Every DiscretizationMethod, in the order messages list them.
inline constexpr std::array kDiscretizationMethods{DiscretizationMethod::finite_difference,
                                                   DiscretizationMethod::assumed_modes};

/// "finite-difference" | "assumed-modes": the name in configurations, messages and files.
constexpr const char* to_string(DiscretizationMethod method) {
  switch (method) {
    case DiscretizationMethod::finite_difference:
      return "finite-difference";
    case DiscretizationMethod::assumed_modes:
      return "assumed-modes";
  }
  return "?";
}

/// Positions in the state vector (docs/model.md (D42), paper eq. 35).
namespace state_index {
inline constexpr int kHeight = 0;           ///< h [m]
inline constexpr int kClimbRate = 1;        ///< ḣ [m/s]
inline constexpr int kAngle = 2;            ///< θ [rad]
inline constexpr int kAngularVelocity = 3;  ///< θ̇ [rad/s]
inline constexpr int kFirstBeam = 4;
inline constexpr int beam_coordinate(int k) { return kFirstBeam + 2 * k; }    ///< c_k
inline constexpr int beam_velocity(int k) { return kFirstBeam + 2 * k + 1; }  ///< ċ_k
}  // namespace state_index

/// Positions in the input vector u = [F, T].
namespace input_index {
inline constexpr int kForce = 0;   ///< F, vertical force on the hub [N]
inline constexpr int kTorque = 1;  ///< T, torque on the hub about Z [N·m]
inline constexpr int kCount = 2;
}  // namespace input_index

/// The quasi-steady trim of docs/model.md (D28) at a given spin rate and climb rate.
struct TrimState {
  Eigen::VectorXd beam_coordinates;  ///< c*, the steady deflection [m or modal amplitude]
  double hub_acceleration = 0.0;     ///< a, uniform vertical acceleration [m/s^2]
  double torque = 0.0;               ///< T*, the drag torque at the trim speed [N·m]
  double force = 0.0;                ///< F*, hub force holding the height (0 if not held) [N]
};

class Dynamics;

/// The scratch memory of evaluations of one Dynamics object (the Model/Data split of
/// Pinocchio: the model is constant, the data it computes with are not). Made by
/// Dynamics::make_workspace(), sized once, and passed by reference to every evaluation that
/// needs scratch, so that a Dynamics object is truly const and may be shared by threads:
/// each thread, integrator or controller owns its workspace. A workspace belongs to the
/// object that made it and must not be used with another one, nor by two threads at once.
/// Its content between calls is nobody's business but the model's (e.g. a trim's cached
/// factorization); results never depend on it.
class DynamicsWorkspace {
 public:
  virtual ~DynamicsWorkspace() = default;
  DynamicsWorkspace(const DynamicsWorkspace&) = delete;
  DynamicsWorkspace& operator=(const DynamicsWorkspace&) = delete;

  /// The object that made it.
  const Dynamics& owner() const { return *owner_; }

 protected:
  /// Only Dynamics implementations make workspaces (an implementation may then rely on
  /// owner() == this meaning "one of mine").
  explicit DynamicsWorkspace(const Dynamics& owner) : owner_(&owner) {}

 private:
  friend class Dynamics;  // make_empty_workspace
  const Dynamics* owner_;
};

class Dynamics {
 public:
  virtual ~Dynamics() = default;

  virtual DiscretizationMethod method() const = 0;  ///< for messages and files (to_string)
  virtual const Parameters& parameters() const = 0;
  virtual int num_beam_coordinates() const = 0;
  /// N_b, the identical blades that deflect alike (docs/model.md (D74)); the beam coordinates
  /// are one blade's, the hub equations carry N_b blades' mass, inertia and loads.
  virtual int num_blades() const { return 1; }
  /// m = m_H + N_b m_b, the mass of the hub and its N_b blades [kg] (D74).
  double total_mass() const {
    return parameters().hub_mass + num_blades() * parameters().beam_mass();
  }
  int num_states() const { return state_index::kFirstBeam + 2 * num_beam_coordinates(); }

  /// A workspace for this object's evaluations, sized for it (allocates; make it once,
  /// outside any time loop).
  virtual std::unique_ptr<DynamicsWorkspace> make_workspace() const = 0;

  // The evaluations below take a workspace made by this object's make_workspace()
  // (HubBeamSystem throws std::invalid_argument for another object's).

  /// ẋ = f(x, u). No allocation.
  virtual void derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const Eigen::Ref<const Eigen::VectorXd>& input,
                          Eigen::Ref<Eigen::VectorXd> state_derivative,
                          DynamicsWorkspace& workspace) const = 0;

  /// ∂f/∂x at (x, u), dense num_states × num_states. No allocation.
  virtual void state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                              const Eigen::Ref<const Eigen::VectorXd>& input,
                              Eigen::Ref<Eigen::MatrixXd> jacobian,
                              DynamicsWorkspace& workspace) const = 0;

  /// Whether f depends on the time t as well (a prescribed hub, docs/model.md (D90)–(D93)). The
  /// time loops always evaluate through derivative_at and state_jacobian_at, which for a model
  /// that does not depend on time are derivative and state_jacobian.
  virtual bool time_dependent() const { return false; }
  /// ẋ = f(t, x, u) at time t [s]. No allocation.
  virtual void derivative_at(double /*time*/, const Eigen::Ref<const Eigen::VectorXd>& state,
                             const Eigen::Ref<const Eigen::VectorXd>& input,
                             Eigen::Ref<Eigen::VectorXd> state_derivative,
                             DynamicsWorkspace& workspace) const {
    derivative(state, input, state_derivative, workspace);
  }
  /// ∂f/∂x at (t, x, u). No allocation.
  virtual void state_jacobian_at(double /*time*/, const Eigen::Ref<const Eigen::VectorXd>& state,
                                 const Eigen::Ref<const Eigen::VectorXd>& input,
                                 Eigen::Ref<Eigen::MatrixXd> jacobian,
                                 DynamicsWorkspace& workspace) const {
    state_jacobian(state, input, jacobian, workspace);
  }

  /// ∂f/∂u = [0; M(q)⁻¹ B_q] in the interleaved layout, num_states × 2. No allocation.
  virtual void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& state,
                            Eigen::Ref<Eigen::MatrixXd> input_matrix,
                            DynamicsWorkspace& workspace) const = 0;

  /// Trim at spin rate ω [rad/s] and climb rate ḣ [m/s]; with hold_height the hub does
  /// not accelerate and the force F* that holds it is returned (docs/model.md (D28)). The workspace
  /// may keep what a later trim at the same ω can reuse (a factorization).
  virtual void trim(double angular_velocity, double climb_rate, bool hold_height,
                    TrimState& trim_state, DynamicsWorkspace& workspace) const = 0;

  /// Generalized momenta M(q) q̇ in q = [h, θ, c]: entries 0 and 1 are p_h and p_θ (D29).
  virtual Eigen::VectorXd generalized_momentum(
      const Eigen::Ref<const Eigen::VectorXd>& state) const = 0;
  /// Kinetic plus potential energy (gravity and bending) [J].
  virtual double energy(const Eigen::Ref<const Eigen::VectorXd>& state) const = 0;

  /// Beam deflection v(x) [m] at station x ∈ [0, L] for the state's beam coordinates.
  virtual double deflection(const Eigen::Ref<const Eigen::VectorXd>& state,
                            double station) const = 0;
  /// Beam velocity v̇(x) [m/s] at station x.
  virtual double deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                                 double station) const = 0;
  /// Generalized coordinates that represent the shape s(x) [m] (FD: sampled at the
  /// nodes; assumed modes: least-squares projection onto the modes).
  virtual Eigen::VectorXd coordinates_from_shape(
      const std::function<double(double)>& shape) const = 0;
  /// Weights ω_k with ∫₀ᴸ v² dx ≈ Σ_k ω_k c_k² (FD: w_j Δx; modes normalised to ∫Φ² = L: L) [m].
  /// Used by the controller's integral beam weighting (docs/model.md (D51)).
  virtual Eigen::VectorXd integral_weights() const = 0;
  /// Stations at which output is written (FD: the nodes) [m].
  virtual Eigen::VectorXd output_stations() const = 0;

  /// Natural angular frequencies of the beam with the hub held fixed, not rotating,
  /// lowest first [rad/s].
  virtual Eigen::VectorXd natural_frequencies() const = 0;
  /// ω_max, the highest angular frequency of the free-hub system at rest [rad/s]: what
  /// bounds an explicit integrator's step (Integrator::max_stable_step, docs/model.md (D44)–(D45)).
  /// With structural damping, the scaled largest |λ| of (D87a).
  virtual double highest_frequency() const = 0;

 protected:
  /// A workspace with no scratch in it, for implementations that need none.
  std::unique_ptr<DynamicsWorkspace> make_empty_workspace() const {
    return std::unique_ptr<DynamicsWorkspace>(new DynamicsWorkspace(*this));
  }
};

}  // namespace rotorbeam
