#include "rotorbeam/model/hub_beam_system.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "model/beam_eigenvalues.hpp"
#include "model/structural_damping.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {
using ConstStridedMap = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>>;

ConstStridedMap beam_coordinates_of(const Eigen::Ref<const Eigen::VectorXd>& state, int n) {
  return ConstStridedMap(state.data() + state_index::kFirstBeam, n);
}
ConstStridedMap beam_velocities_of(const Eigen::Ref<const Eigen::VectorXd>& state, int n) {
  return ConstStridedMap(state.data() + state_index::kFirstBeam + 1, n);
}

// Out of line, so that the check in HubBeamSystem::own stays a compare and a branch.
[[noreturn, gnu::noinline, gnu::cold]] void throw_foreign_workspace(const std::string& method) {
  throw std::invalid_argument(method +
                              " beam: the workspace was made by another Dynamics object (each "
                              "object needs its own, from its make_workspace())");
}
}  // namespace

// Values handed between the steps of one evaluation, sized once (the time loop must not
// allocate), and the trim's factorization, which a later trim at the same spin rate reuses.
class HubBeamSystem::Workspace final : public DynamicsWorkspace {
 public:
  Workspace(const HubBeamSystem& system, int n, Eigen::Index grid_size)
      : DynamicsWorkspace(system) {
    for (auto* v :
         {&grid_velocity, &grid_normal, &grid_scratch, &grid_lift_dt, &grid_lift_dp, &grid_drag_dt,
          &grid_drag_dp, &grid_normal_dt, &grid_normal_dp, &grid_tangential, &grid_vertical}) {
      v->setZero(grid_size);
    }
    grid_loads.resize(static_cast<std::size_t>(grid_size));
    grid_load_derivatives.resize(static_cast<std::size_t>(grid_size));
    aero = system.aerodynamics_->make_workspace(grid_size);
    for (auto* v : {&coordinates, &stiffness, &rhs, &unit, &jacobian_coordinates,
                    &jacobian_velocities, &jacobian_mass_times_c, &jacobian_mass_times_cdot,
                    &centrifugal, &tension, &tension_rate, &damping}) {
      v->setZero(n);
    }
    for (auto* v :
         {&forces, &accelerations, &column, &jacobian_forces, &jacobian_column, &inflow_forces}) {
      v->setZero(n + 2);
    }
  }

  // On the load grid (size of x_g).
  Eigen::VectorXd grid_velocity;  ///< v̇(x_g) = S ċ [m/s]; S e_k in the Jacobian's ċ_k columns
  Eigen::VectorXd grid_normal;    ///< W_g f_n,g [N]
  Eigen::VectorXd grid_scratch;
  /// W_g ∂(ℓ, d, f_n)/∂(U_t, U_p) at the state [N·s/m]
  Eigen::VectorXd grid_lift_dt, grid_lift_dp, grid_drag_dt, grid_drag_dp, grid_normal_dt,
      grid_normal_dp;
  /// U_t, U_p at x_g without induced velocity [m/s]: what the uniform inflow solve needs
  Eigen::VectorXd grid_tangential, grid_vertical;
  /// The air loads ℓ, d, f_n at x_g [N/m] and their ∂/∂(U_t, U_p) [N·s/m²]
  std::vector<SectionLoads> grid_loads;
  std::vector<SectionLoadDerivatives> grid_load_derivatives;
  /// The last uniform inflow (docs/model.md (D70)), for the Jacobian's inflow term (zero
  /// without one)
  UniformInflow inflow;
  /// What the air-load model's inflow solvers keep between evaluations (its warm starts),
  /// made by it for the load grid; the answers do not depend on it beyond the solvers'
  /// tolerances (tests/blade_element_test.cpp, grid_loads_test.cpp).
  std::unique_ptr<AeroWorkspace> aero;
  /// ∂b/∂v_i at the state, for the Jacobian's inflow term (D71) [N·s/m]
  Eigen::VectorXd inflow_forces;
  // Per beam coordinate (n).
  Eigen::VectorXd coordinates;  ///< c, set by generalized_forces
  Eigen::VectorXd stiffness;    ///< K c
  Eigen::VectorXd damping;      ///< K ċ, for the damping −μ K ċ (D87)
  Eigen::VectorXd rhs;          ///< ċ in generalized_forces; the trim's right-hand side
  Eigen::VectorXd unit;         ///< e_k
  Eigen::VectorXd jacobian_coordinates, jacobian_velocities, jacobian_mass_times_c,
      jacobian_mass_times_cdot;
  // Stiffening (D60): K_G c, K_J c and K_J ċ (state_jacobian); cᵀ K_J c of the last
  // generalized_forces [kg·m²].
  Eigen::VectorXd centrifugal, tension, tension_rate;
  double tension_inertia = 0.0;
  // Per generalized coordinate q = [h, θ, c] (n + 2).
  Eigen::VectorXd forces, accelerations, column, jacobian_forces, jacobian_column;
  // The trim: LU of K + ω² K_G − ω² sin²α M_cc, for the key ω² sin²α (unstiffened) or ω²
  // (stiffened) [rad²/s²] (−1: none yet).
  Eigen::SparseLU<Eigen::SparseMatrix<double>> trim_solver;
  double trim_solver_shift = -1.0;
  /// The ω² [rad²/s²] at which a stiffened trim last passed the static-stability check (−1: none).
  double trim_checked_speed2 = -1.0;
  /// ω₁² of the fixed-hub beam [rad²/s²], found at the first trim (−1: not yet): the
  /// centrifugal softening ω² sin²α at which the trim has no stable equilibrium. Not at
  /// construction, which would cost a dense eigenproblem (seconds at N = 1001) per model.
  double lowest_stiffness_eigenvalue = -1.0;
  /// Where state_jacobian also writes its pieces (force_jacobian), or nullptr
  ForceJacobian* jacobian_parts = nullptr;
};

std::unique_ptr<DynamicsWorkspace> HubBeamSystem::make_workspace() const {
  return std::make_unique<Workspace>(*this, num_coordinates_, grid_points_.size());
}

HubBeamSystem::Workspace& HubBeamSystem::own(DynamicsWorkspace& workspace) const {
  // Only make_workspace() above makes a DynamicsWorkspace whose owner is a HubBeamSystem.
  if (&workspace.owner() != this) [[unlikely]]
    throw_foreign_workspace(to_string(method()));
  return static_cast<Workspace&>(workspace);
}

void HubBeamSystem::keep_jacobian_parts(DynamicsWorkspace& workspace, ForceJacobian* parts) const {
  own(workspace).jacobian_parts = parts;
}

HubBeamSystem::HubBeamSystem(const Parameters& parameters,
                             std::shared_ptr<const AerodynamicModel> aerodynamics)
    : parameters_(parameters), aerodynamics_(std::move(aerodynamics)) {
  parameters_.validate();
  assert(aerodynamics_);
  sin_alpha_ = std::sin(parameters_.angle_of_attack);
  cos_alpha_ = std::cos(parameters_.angle_of_attack);
  // N_b identical blades deflecting alike (docs/model.md (D74)): the hub rows carry N_b blades.
  blades_ = aerodynamics_->num_blades();
  uniform_inflow_ = aerodynamics_->has_uniform_inflow();
  assert(blades_ >= 1.0);
  total_mass_ = parameters_.hub_mass + blades_ * parameters_.beam_mass();
  stiffened_ = parameters_.centrifugal_stiffening;
}

double HubBeamSystem::tension_function(double x) const {
  const double length = parameters_.length;
  if (const auto& sections = parameters_.sections) {
    // (D83): N(x) = L² ∫_ξ¹ m(ξ') (r/L + ξ') dξ', ξ = x/L; past the tip with m(1).
    const double xi = x / length, offset = parameters_.hub_radius / length;
    const double integral = xi <= 1.0 ? sections->mass_moment_integral(xi, 1.0, offset)
                                      : -sections->mass_moment_integral(1.0, xi, offset);
    return length * length * integral;
  }
  return parameters_.mass_per_length() *
         (parameters_.hub_radius * (length - x) + 0.5 * (length * length - x * x));
}

void HubBeamSystem::finish_setup() {
  height_border_ = cos_alpha_ * mass_coupling_;
  angle_border_ = -sin_alpha_ * moment_coupling_;
  hub_height_border_ = blades_ * height_border_;
  hub_angle_border_ = blades_ * angle_border_;
  // N_b Cᵀ M_cc⁻¹ C (D74): the hub rows see N_b blades, each blade's rows its own coupling.
  schur_hh_ = blades_ * (height_border_.array().square() / beam_mass_.array()).sum();
  schur_ht_ = blades_ * (height_border_.array() * angle_border_.array() / beam_mass_.array()).sum();
  schur_tt_ = blades_ * (angle_border_.array().square() / beam_mass_.array()).sum();
  stiffness_sparse_ = stiffness_dense_.sparseView(0.0, 0.0);
  if (centrifugal_stiffness_.size() == 0)
    centrifugal_stiffness_ = Eigen::MatrixXd::Zero(num_coordinates_, num_coordinates_);
  if (spin_tension_.size() == 0)
    spin_tension_ = Eigen::MatrixXd::Zero(num_coordinates_, num_coordinates_);
  centrifugal_sparse_ = centrifugal_stiffness_.sparseView(0.0, 0.0);
  // (D87): μ = 2ζ/ω₁₀ with this discretization's own first clamped frequency, so that its
  // first mode has the damping ratio ζ exactly.
  if (parameters_.damping_ratio > 0.0) {
    damping_factor_ = stiffness_damping_factor(
        parameters_.damping_ratio, lowest_real_eigenvalue(stiffness_sparse_, beam_mass_));
  }
}

// The air loads on the grid from the section speeds in workspace.grid_tangential/_vertical,
// with the model's inflow (the uniform one (D70), or per station), (D15) or (D65)–(D68).
// Sets W_g f_n,g in workspace.grid_normal; returns the hub's lift Σ N_b W ℓ [N] and drag
// moment Σ N_b W (r+x) d [N·m] (N_b identical blades, docs/model.md §13, (D74)).
std::pair<double, double> HubBeamSystem::air_loads(double climb_rate, Workspace& workspace) const {
  workspace.inflow = aerodynamics_->grid_loads(
      {grid_points_, grid_weights_, workspace.grid_tangential, workspace.grid_vertical, climb_rate},
      *workspace.aero, workspace.grid_loads);
  double lift_total = 0.0;
  double drag_moment = 0.0;
  for (Eigen::Index g = 0; g < grid_points_.size(); ++g) {
    const double arm = parameters_.hub_radius + grid_points_[g];
    const SectionLoads& loads = workspace.grid_loads[static_cast<std::size_t>(g)];
    lift_total += grid_weights_[g] * loads.lift;
    drag_moment += grid_weights_[g] * arm * loads.drag;
    workspace.grid_normal[g] = grid_weights_[g] * loads.normal;
  }
  return {blades_ * lift_total, blades_ * drag_moment};
}

// docs/model.md (D24), one form for finite differences and assumed modes, with N_b blades (D74):
//   b_h = −m g + N_b Σ_g W_g ℓ_g + F                       (m = m_H + N_b m_b)
//   b_θ = −2 N_b sin²α θ̇ cᵀM_cc ċ − N_b Σ_g W_g (r+x_g) d_g + T
//   b_c = θ̇² sin²α M_cc c − g cos α m_c − K c + Sᵀ(W ∘ f_n)  (one blade's: the rows over N_b)
// and, when stiffened (D60), b_θ gains 2 N_b θ̇ cᵀ K_J ċ (= −J̇_G θ̇) and b_c gains −θ̇² K_G c.
void HubBeamSystem::generalized_forces(const Eigen::Ref<const Eigen::VectorXd>& state,
                                       const Eigen::Ref<const Eigen::VectorXd>& input,
                                       Eigen::Ref<Eigen::VectorXd> forces,
                                       Workspace& workspace) const {
  const int n = num_coordinates_;
  const double climb_rate = state[state_index::kClimbRate];
  const double angular_velocity = state[state_index::kAngularVelocity];
  const double radius = parameters_.hub_radius;

  Eigen::VectorXd& velocities = workspace.rhs;
  Eigen::VectorXd& grid_velocity = workspace.grid_velocity;
  Eigen::VectorXd& grid_normal = workspace.grid_normal;
  velocities = beam_velocities_of(state, n);
  sample_on_grid(velocities, grid_velocity);
  for (Eigen::Index g = 0; g < grid_points_.size(); ++g) {
    // docs/model.md (D3): U_t = (r+x) θ̇ − v̇ sin α,  U_p = ḣ + v̇ cos α.
    workspace.grid_tangential[g] =
        (radius + grid_points_[g]) * angular_velocity - sin_alpha_ * grid_velocity[g];
    workspace.grid_vertical[g] = climb_rate + cos_alpha_ * grid_velocity[g];
  }
  const auto [lift_total, drag_moment] = air_loads(climb_rate, workspace);
  auto beam_forces = forces.tail(n);
  project_from_grid(grid_normal, beam_forces);

  Eigen::VectorXd& coordinates = workspace.coordinates;
  Eigen::VectorXd& stiffness_forces = workspace.stiffness;
  coordinates = beam_coordinates_of(state, n);
  apply_stiffness(coordinates, stiffness_forces);
  const double sin2 = sin_alpha_ * sin_alpha_;
  const double gravity = parameters_.gravity;
  double coriolis = 0.0;  // cᵀ M_cc ċ
  for (int k = 0; k < n; ++k) {
    const double mass_times_c = beam_mass_[k] * coordinates[k];
    coriolis += mass_times_c * velocities[k];
    beam_forces[k] += angular_velocity * angular_velocity * sin2 * mass_times_c -
                      gravity * cos_alpha_ * mass_coupling_[k] - stiffness_forces[k];
  }
  if (damping_factor_ > 0.0) {
    // (D87): structural damping −μ K ċ, internal to the beam.
    apply_stiffness(velocities, workspace.damping);
    beam_forces -= damping_factor_ * workspace.damping;
  }
  forces[0] = -total_mass_ * gravity + lift_total + input[input_index::kForce];
  forces[1] = -2.0 * blades_ * sin2 * angular_velocity * coriolis - drag_moment +
              input[input_index::kTorque];
  workspace.tension_inertia = 0.0;
  if (stiffened_) {
    double tension_rate = 0.0;
    add_centrifugal_terms(coordinates, velocities, angular_velocity * angular_velocity, beam_forces,
                          workspace.centrifugal, workspace.tension_inertia, tension_rate);
    forces[1] += 2.0 * blades_ * angular_velocity * tension_rate;
  }
}

// Arrow solve of M q̈ = b (docs/model.md (D26), (D74)): with b_c one blade's rows (M's over N_b),
// eliminate the beam block,
//   (A − N_b Cᵀ M_cc⁻¹ C) [ḧ, θ̈]ᵀ = b_hub − N_b Cᵀ M_cc⁻¹ b_c,   c̈ = M_cc⁻¹ (b_c − C [ḧ, θ̈]ᵀ),
// A = diag(m_H + N_b m_b, I_H + N_b J_b(c)). Only M_θθ depends on the state; N_b Cᵀ M_cc⁻¹ C is
// constant. O(n), no allocation.
void HubBeamSystem::accelerations(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                                  const Eigen::Ref<const Eigen::VectorXd>& forces,
                                  Eigen::Ref<Eigen::VectorXd> result) const {
  accelerations(beam_coordinates,
                stiffened_ ? spin_tension_form(beam_coordinates, beam_coordinates) : 0.0, forces,
                result);
}

void HubBeamSystem::accelerations(const Eigen::Ref<const Eigen::VectorXd>& beam_coordinates,
                                  double tension_inertia,
                                  const Eigen::Ref<const Eigen::VectorXd>& forces,
                                  Eigen::Ref<Eigen::VectorXd> result) const {
  const int n = num_coordinates_;
  // M_θθ = I_H + N_b J_b(c) (D74), each factor N_b exact when N_b = 1.
  double spin_inertia = parameters_.hub_inertia + blades_ * beam_rotary_inertia_;
  double reduced_height = forces[0];
  double reduced_angle = forces[1];
  const double hub_sin2 = blades_ * sin_alpha_ * sin_alpha_;
  for (int k = 0; k < n; ++k) {
    spin_inertia += hub_sin2 * beam_mass_[k] * beam_coordinates[k] * beam_coordinates[k];
    const double scaled = forces[2 + k] / beam_mass_[k];
    reduced_height -= hub_height_border_[k] * scaled;
    reduced_angle -= hub_angle_border_[k] * scaled;
  }
  // J(c) gains −cᵀ K_J c (D57), (D60).
  if (stiffened_) spin_inertia -= blades_ * tension_inertia;
  const double s00 = total_mass_ - schur_hh_;
  const double s01 = -schur_ht_;
  const double s11 = spin_inertia - schur_tt_;
  const double determinant = s00 * s11 - s01 * s01;
  const double height_acceleration = (s11 * reduced_height - s01 * reduced_angle) / determinant;
  const double angular_acceleration = (s00 * reduced_angle - s01 * reduced_height) / determinant;
  for (int k = 0; k < n; ++k) {
    result[2 + k] = (forces[2 + k] - height_border_[k] * height_acceleration -
                     angle_border_[k] * angular_acceleration) /
                    beam_mass_[k];
  }
  result[0] = height_acceleration;
  result[1] = angular_acceleration;
}

void HubBeamSystem::derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                               const Eigen::Ref<const Eigen::VectorXd>& input,
                               Eigen::Ref<Eigen::VectorXd> state_derivative,
                               DynamicsWorkspace& workspace) const {
  const int n = num_coordinates_;
  Workspace& ws = own(workspace);
  generalized_forces(state, input, ws.forces, ws);
  // ws.coordinates holds c, ws.tension_inertia cᵀ K_J c after generalized_forces.
  accelerations(ws.coordinates, ws.tension_inertia, ws.forces, ws.accelerations);
  state_derivative[state_index::kHeight] = state[state_index::kClimbRate];
  state_derivative[state_index::kClimbRate] = ws.accelerations[0];
  state_derivative[state_index::kAngle] = state[state_index::kAngularVelocity];
  state_derivative[state_index::kAngularVelocity] = ws.accelerations[1];
  for (int k = 0; k < n; ++k) {
    state_derivative[state_index::beam_coordinate(k)] = state[state_index::beam_velocity(k)];
    state_derivative[state_index::beam_velocity(k)] = ws.accelerations[2 + k];
  }
}

double HubBeamSystem::driven_derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        const Eigen::Ref<const Eigen::VectorXd>& input,
                                        double angular_acceleration,
                                        Eigen::Ref<Eigen::VectorXd> state_derivative,
                                        DynamicsWorkspace& workspace) const {
  const int n = num_coordinates_;
  Workspace& ws = own(workspace);
  generalized_forces(state, input, ws.forces, ws);
  const double torque = driven_accelerations(ws.coordinates, ws.tension_inertia, ws.forces,
                                             angular_acceleration, ws.accelerations);
  state_derivative[state_index::kHeight] = state[state_index::kClimbRate];
  state_derivative[state_index::kClimbRate] = ws.accelerations[0];
  state_derivative[state_index::kAngle] = state[state_index::kAngularVelocity];
  state_derivative[state_index::kAngularVelocity] = angular_acceleration;
  for (int k = 0; k < n; ++k) {
    state_derivative[state_index::beam_coordinate(k)] = state[state_index::beam_velocity(k)];
    state_derivative[state_index::beam_velocity(k)] = ws.accelerations[2 + k];
  }
  return torque;
}

void HubBeamSystem::input_matrix(const Eigen::Ref<const Eigen::VectorXd>& state,
                                 Eigen::Ref<Eigen::MatrixXd> result,
                                 DynamicsWorkspace& workspace) const {
  const int n = num_coordinates_;
  Workspace& ws = own(workspace);
  ws.coordinates = beam_coordinates_of(state, n);
  result.setZero();
  for (int input = 0; input < input_index::kCount; ++input) {
    // B_q puts F on the h row and T on the θ row (docs/model.md (D25)).
    ws.column.setZero();
    ws.column[input == input_index::kForce ? 0 : 1] = 1.0;
    accelerations(ws.coordinates, ws.column, ws.accelerations);
    result(state_index::kClimbRate, input) = ws.accelerations[0];
    result(state_index::kAngularVelocity, input) = ws.accelerations[1];
    for (int k = 0; k < n; ++k) {
      result(state_index::beam_velocity(k), input) = ws.accelerations[2 + k];
    }
  }
}

// ∂f/∂x. The acceleration rows follow from M q̈ = b: ∂q̈/∂x = M⁻¹ (∂b/∂x − (∂M/∂x) q̈),
// where only M_θθ depends on the state (∂M_θθ/∂c_k = N_b (2 sin²α (M_cc c)_k − 2 (K_J c)_k)); the
// θ row's blade terms carry N_b (D74), the beam rows are one blade's.
// Driven (D93): M_hh, M_hc, M_cc and M_cθ are constant, so ∂(ḧ, c̈)/∂x solves those rows with
// ∂b/∂x alone (θ̈ fixed), and the θ̇ row is zero.
void HubBeamSystem::state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                                   const Eigen::Ref<const Eigen::VectorXd>& input,
                                   Eigen::Ref<Eigen::MatrixXd> result,
                                   DynamicsWorkspace& workspace) const {
  fill_state_jacobian(state, input, result, own(workspace), false);
}

void HubBeamSystem::driven_state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                                          const Eigen::Ref<const Eigen::VectorXd>& input,
                                          Eigen::Ref<Eigen::MatrixXd> result,
                                          DynamicsWorkspace& workspace) const {
  fill_state_jacobian(state, input, result, own(workspace), true);
}

void HubBeamSystem::fill_state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        const Eigen::Ref<const Eigen::VectorXd>& input,
                                        Eigen::Ref<Eigen::MatrixXd> jacobian, Workspace& ws,
                                        bool driven) const {
  const int n = num_coordinates_;
  const Eigen::Index grid_size = grid_points_.size();
  const double climb_rate = state[state_index::kClimbRate];
  const double angular_velocity = state[state_index::kAngularVelocity];
  const double radius = parameters_.hub_radius;
  const double sin2 = sin_alpha_ * sin_alpha_;
  const double blades = blades_;  // N_b (D74)

  generalized_forces(state, input, ws.forces, ws);
  accelerations(ws.coordinates, ws.forces, ws.accelerations);
  const double angular_acceleration = ws.accelerations[1];  // θ̈ at the state
  Eigen::VectorXd& coordinates = ws.jacobian_coordinates;
  Eigen::VectorXd& velocities = ws.jacobian_velocities;
  coordinates = beam_coordinates_of(state, n);
  velocities = beam_velocities_of(state, n);
  Eigen::VectorXd& grid_velocity = ws.grid_velocity;
  Eigen::VectorXd& grid_lift_dt = ws.grid_lift_dt;
  Eigen::VectorXd& grid_lift_dp = ws.grid_lift_dp;
  Eigen::VectorXd& grid_drag_dt = ws.grid_drag_dt;
  Eigen::VectorXd& grid_drag_dp = ws.grid_drag_dp;
  Eigen::VectorXd& grid_normal_dt = ws.grid_normal_dt;
  Eigen::VectorXd& grid_normal_dp = ws.grid_normal_dp;
  Eigen::VectorXd& grid_scratch = ws.grid_scratch;

  // Load derivatives on the grid, weighted by W_g (N_b W_g on the hub's lift and drag)
  // (grid_velocity, the section speeds without inflow in grid_tangential and grid_vertical,
  // and the uniform inflow are set by generalized_forces).
  const bool uniform_inflow = uniform_inflow_;
  aerodynamics_->grid_load_derivatives(
      {grid_points_, grid_weights_, ws.grid_tangential, ws.grid_vertical, climb_rate},
      ws.inflow.induced_velocity, *ws.aero, ws.grid_load_derivatives);
  for (Eigen::Index g = 0; g < grid_size; ++g) {
    const SectionLoadDerivatives& d = ws.grid_load_derivatives[static_cast<std::size_t>(g)];
    const double w = grid_weights_[g];
    grid_lift_dt[g] = blades * w * d.by_tangential_speed.lift;
    grid_lift_dp[g] = blades * w * d.by_vertical_speed.lift;
    grid_drag_dt[g] = blades * w * d.by_tangential_speed.drag;
    grid_drag_dp[g] = blades * w * d.by_vertical_speed.drag;
    grid_normal_dt[g] = w * d.by_tangential_speed.normal;
    grid_normal_dp[g] = w * d.by_vertical_speed.normal;
  }
  const auto arms = (radius + grid_points_.array());
  Eigen::VectorXd& mass_times_c = ws.jacobian_mass_times_c;
  Eigen::VectorXd& mass_times_cdot = ws.jacobian_mass_times_cdot;
  mass_times_c = beam_mass_.cwiseProduct(coordinates);
  mass_times_cdot = beam_mass_.cwiseProduct(velocities);
  // Stiffening (D60): K_G c, K_J c and K_J ċ (K_G ċ, into ws.unit, is not needed).
  Eigen::VectorXd& tension = ws.tension;
  Eigen::VectorXd& tension_rate = ws.tension_rate;
  if (stiffened_) {
    apply_centrifugal_stiffness(coordinates, ws.centrifugal, tension);
    apply_centrifugal_stiffness(velocities, ws.unit, tension_rate);
  }

  Eigen::VectorXd& db = ws.jacobian_forces;
  Eigen::VectorXd& column = ws.jacobian_column;
  // docs/model.md (D71): v_i = v(T(x, v_i), ḣ) gives dv_i/dx_j = (v_T ∂T/∂x_j + v_V δ_jḣ) /
  // (1 − v_T ∂T/∂v_i), and every column gains dv_i/dx_j ∂b/∂v_i; ∂T/∂x_j is the column's b_h,
  // ∂b/∂v_i the aerodynamic part of the ḣ column (v_i adds to every U_p).
  Eigen::VectorXd& inflow_forces = ws.inflow_forces;
  if (uniform_inflow) {
    inflow_forces[0] = grid_lift_dp.sum();
    inflow_forces[1] = -(arms * grid_drag_dp.array()).sum();
    project_from_grid(grid_normal_dp, inflow_forces.tail(n));
  }
  ForceJacobian* const parts = ws.jacobian_parts;
  if (parts != nullptr && uniform_inflow) parts->inflow_forces = inflow_forces;
  const auto store_column = [&](int state_column) {
    if (parts != nullptr) parts->local.col(state_column) = db;  // before the inflow's term
    if (uniform_inflow) {
      const UniformInflow& v = ws.inflow;
      const double by_climb = state_column == state_index::kClimbRate ? v.by_climb_speed : 0.0;
      double rate = 0.0;  // dv_i/dx_j
      // ∂T/∂v at v_i itself: the hub-force row of ∂b/∂v_i (the solve's own is that of its last
      // Newton iterate, up to ~1e-8 m/s away, which left 1e-11 in the Jacobian).
      const double thrust_by_inflow = inflow_forces[0];
      if (std::isinf(v.by_thrust)) {
        // T = 0 in hover (v_i ∝ √T): the limit v_T → ∞ of the quotient.
        if (thrust_by_inflow != 0.0) rate = -db[0] / thrust_by_inflow;
      } else {
        rate = (v.by_thrust * db[0] + by_climb) / (1.0 - v.by_thrust * thrust_by_inflow);
      }
      db += rate * inflow_forces;
      if (parts != nullptr) parts->inflow_rates[state_column] = rate;
    }
    if (driven) {
      driven_accelerations(coordinates, 0.0, db, 0.0, column);
    } else {
      accelerations(coordinates, db, column);
    }
    jacobian(state_index::kClimbRate, state_column) = column[0];
    jacobian(state_index::kAngularVelocity, state_column) = column[1];
    for (int k = 0; k < n; ++k)
      jacobian(state_index::beam_velocity(k), state_column) = column[2 + k];
  };

  jacobian.setZero();
  jacobian(state_index::kHeight, state_index::kClimbRate) = 1.0;
  jacobian(state_index::kAngle, state_index::kAngularVelocity) = 1.0;
  for (int k = 0; k < n; ++k) {
    jacobian(state_index::beam_coordinate(k), state_index::beam_velocity(k)) = 1.0;
  }

  // Column ḣ: U_p depends on ḣ.
  db[0] = grid_lift_dp.sum();
  db[1] = -(arms * grid_drag_dp.array()).sum();
  project_from_grid(grid_normal_dp, db.tail(n));
  store_column(state_index::kClimbRate);

  // Column θ̇: U_t = (r+x) θ̇ − …, and the Coriolis and centrifugal terms.
  db[0] = (arms * grid_lift_dt.array()).sum();
  db[1] = -2.0 * blades * sin2 * mass_times_c.dot(velocities) -
          (arms.square() * grid_drag_dt.array()).sum();
  grid_scratch = (arms * grid_normal_dt.array()).matrix();
  project_from_grid(grid_scratch, db.tail(n));
  db.tail(n) += 2.0 * angular_velocity * sin2 * mass_times_c;
  if (stiffened_) {
    db[1] += 2.0 * blades * tension.dot(velocities);
    db.tail(n) -= (2.0 * angular_velocity) * ws.centrifugal;
  }
  store_column(state_index::kAngularVelocity);

  for (int k = 0; k < n; ++k) {
    // Column c_k: centrifugal softening, stiffness, and M_θθ(c).
    db[0] = 0.0;
    db[1] = -2.0 * blades * sin2 *
            (angular_velocity * mass_times_cdot[k] + mass_times_c[k] * angular_acceleration);
    db.tail(n) = -stiffness_dense_.col(k);
    db[2 + k] += angular_velocity * angular_velocity * sin2 * beam_mass_[k];
    if (stiffened_) {
      db[1] +=
          2.0 * blades * (angular_velocity * tension_rate[k] + tension[k] * angular_acceleration);
      db.tail(n) -= (angular_velocity * angular_velocity) * centrifugal_stiffness_.col(k);
    }
    store_column(state_index::beam_coordinate(k));

    // Column ċ_k: the section speeds, and the Coriolis term.
    ws.unit.setZero();
    ws.unit[k] = 1.0;
    sample_on_grid(ws.unit, grid_velocity);  // S e_k
    const auto shape = grid_velocity.array();
    db[0] =
        ((-sin_alpha_ * grid_lift_dt.array() + cos_alpha_ * grid_lift_dp.array()) * shape).sum();
    db[1] =
        -2.0 * blades * sin2 * angular_velocity * mass_times_c[k] -
        (arms * (-sin_alpha_ * grid_drag_dt.array() + cos_alpha_ * grid_drag_dp.array()) * shape)
            .sum();
    grid_scratch =
        ((-sin_alpha_ * grid_normal_dt.array() + cos_alpha_ * grid_normal_dp.array()) * shape)
            .matrix();
    project_from_grid(grid_scratch, db.tail(n));
    if (stiffened_) db[1] += 2.0 * blades * angular_velocity * tension[k];
    if (damping_factor_ > 0.0) db.tail(n) -= damping_factor_ * stiffness_dense_.col(k);  // (D87)
    store_column(state_index::beam_velocity(k));
  }
}

// docs/model.md (D28), trim: θ̇ = ω, θ̈ = 0, ċ = c̈ = 0, ḧ = a. Then (D9) gives a (or F*), (D10)
// gives T* = N_b Σ W (r+x) d (with m = m_H + N_b m_b and N_b blades' lift, (D74)), and (D11), one
// blade's, is linear in c*:
//   (K + ω² K_G − ω² sin²α M_cc) c* = Sᵀ(W ∘ f_n) − (g + a) cos α m_c      (K_G = 0 unstiffened).
void HubBeamSystem::trim(double angular_velocity, double climb_rate, bool hold_height,
                         TrimState& trim_state, DynamicsWorkspace& workspace) const {
  const int n = num_coordinates_;
  Workspace& ws = own(workspace);
  Eigen::VectorXd& grid_normal = ws.grid_normal;
  Eigen::VectorXd& rhs = ws.rhs;
  const double radius = parameters_.hub_radius;
  for (Eigen::Index g = 0; g < grid_points_.size(); ++g) {
    ws.grid_tangential[g] = (radius + grid_points_[g]) * angular_velocity;
    ws.grid_vertical[g] = climb_rate;
  }
  // The loads with the inflow at ω (D70): the trim sees the same air as the time simulation.
  const auto [lift_total, drag_moment] = air_loads(climb_rate, ws);
  const double weight = total_mass_ * parameters_.gravity;
  if (hold_height) {
    trim_state.hub_acceleration = 0.0;
    trim_state.force = weight - lift_total;
  } else {
    trim_state.hub_acceleration = (lift_total - weight) / total_mass_;
    trim_state.force = 0.0;
  }
  trim_state.torque = drag_moment;

  project_from_grid(grid_normal, rhs);
  rhs -= (parameters_.gravity + trim_state.hub_acceleration) * cos_alpha_ * mass_coupling_;
  const double speed2 = angular_velocity * angular_velocity;
  const double shift = speed2 * sin_alpha_ * sin_alpha_;
  if (ws.lowest_stiffness_eigenvalue < 0.0) {
    ws.lowest_stiffness_eigenvalue =
        std::max(0.0, lowest_real_eigenvalue(stiffness_sparse_, beam_mass_));
  }
  if (!stiffened_ && shift >= ws.lowest_stiffness_eigenvalue) {
    // Centrifugal softening has cancelled the first mode's stiffness: no stable trim.
    throw RunError("trim at " + fmt::format("{:f}", angular_velocity) +
                   " rad/s: the spinning beam has no stable static equilibrium (ω sin α = " +
                   std::to_string(std::sqrt(shift)) +
                   " rad/s reaches the first bending frequency " +
                   std::to_string(std::sqrt(ws.lowest_stiffness_eigenvalue)) +
                   " rad/s; this model has no centrifugal stiffening)");
  }
  if (stiffened_ && shift >= ws.lowest_stiffness_eigenvalue && speed2 != ws.trim_checked_speed2) {
    // The tension only raises the frequencies (K_G is positive semi-definite for assumed modes;
    // for the collocated finite differences a test checks it over 0–400 rad/s), so below
    // ω sin α = ω₁₀ the trim is statically stable without this check. Above, the lowest
    // eigenvalue of M_cc⁻¹ (K + ω² K_G) at this speed must exceed ω² sin²α (D62).
    const double lowest =
        lowest_real_eigenvalue(stiffness_sparse_ + speed2 * centrifugal_sparse_, beam_mass_);
    if (shift >= lowest) {
      throw RunError("trim at " + fmt::format("{:f}", angular_velocity) +
                     " rad/s: the spinning beam has no stable static equilibrium (ω sin α = " +
                     std::to_string(std::sqrt(shift)) +
                     " rad/s reaches the lowest centrifugally stiffened bending frequency " +
                     std::to_string(std::sqrt(std::max(0.0, lowest))) + " rad/s)");
    }
    ws.trim_checked_speed2 = speed2;
  }
  const double key = stiffened_ ? speed2 : shift;
  if (key != ws.trim_solver_shift) {
    Eigen::SparseMatrix<double> shifted = stiffness_sparse_;
    if (stiffened_) shifted += speed2 * centrifugal_sparse_;
    for (int k = 0; k < n; ++k) shifted.coeffRef(k, k) -= shift * beam_mass_[k];
    ws.trim_solver.compute(shifted);
    if (ws.trim_solver.info() != Eigen::Success) {
      ws.trim_solver_shift = -1.0;
      throw RunError("trim at " + std::to_string(angular_velocity) +
                     " rad/s: the spinning beam has no static equilibrium (centrifugal "
                     "softening ω² sin²α reaches the bending stiffness)");
    }
    ws.trim_solver_shift = key;
  }
  trim_state.beam_coordinates = ws.trim_solver.solve(rhs);
}

Eigen::VectorXd HubBeamSystem::natural_frequencies() const {
  // Hub held fixed: M_cc c̈ + K c = 0.
  const Eigen::MatrixXd dynamic = beam_mass_.cwiseInverse().asDiagonal() * stiffness_dense_;
  Eigen::VectorXd omegas = general_eigenvalues(dynamic).real().cwiseMax(0.0).cwiseSqrt();
  std::sort(omegas.begin(), omegas.end());
  return omegas;
}

double HubBeamSystem::highest_frequency() const {
  std::call_once(highest_frequency_once_, [this] {
    // Free hub at rest: eliminating ḧ, θ̈ gives (M_cc − N_b C A₀⁻¹ Cᵀ) c̈ + K c = 0,
    // A₀ = diag(m_H + N_b m_b, I_H + N_b ∫ρA (r+x)²) (D74).
    const double spin_inertia = parameters_.hub_inertia + blades_ * beam_rotary_inertia_;
    Eigen::MatrixXd effective_mass = beam_mass_.asDiagonal();
    effective_mass -= height_border_ * hub_height_border_.transpose() / total_mass_;
    effective_mass -= angle_border_ * hub_angle_border_.transpose() / spin_inertia;
    const Eigen::MatrixXd dynamic = effective_mass.lu().solve(stiffness_dense_);
    const Eigen::VectorXcd eigenvalues = general_eigenvalues(dynamic);
    highest_frequency_ =
        std::sqrt(eigenvalues.size() > 0 ? eigenvalues.cwiseAbs().maxCoeff() : 0.0);
    // (D87a): the damped system's fast real roots.
    if (damping_factor_ > 0.0)
      highest_frequency_ = damped_step_frequency(eigenvalues, damping_factor_);
  });
  return highest_frequency_;
}

}  // namespace rotorbeam
