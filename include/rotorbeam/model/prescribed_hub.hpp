#pragma once
// A hub driven at a prescribed speed (docs/model.md (D90)–(D93)): the same hub–beam system, with
// θ̇(t) a given function of time instead of the result of a torque. The state keeps its θ and
// θ̇ rows (θ̇' = θ̈(t) of the profile, so θ̇ follows the profile to the integrator's error), the
// vertical motion h and the beam stay free, and the torque the drive supplies is an output
// (drive_torque). The model depends on time: the time loops call derivative_at and
// state_jacobian_at; the untimed derivative, state_jacobian and input_matrix are refused
// (std::logic_error), which is why the controllers that linearize the plant (SDRE, PD) are not
// offered with a prescribed hub.

#include "rotorbeam/model/hub_beam_system.hpp"
#include "rotorbeam/model/spin_profile.hpp"

namespace rotorbeam {

class PrescribedHub final : public Dynamics {
 public:
  /// `system` must outlive this object.
  PrescribedHub(const HubBeamSystem& system, SpinProfile profile)
      : system_(system), profile_(std::move(profile)) {}

  const HubBeamSystem& system() const { return system_; }
  const SpinProfile& profile() const { return profile_; }

  /// The torque T_d [N·m] the drive supplies at (t, x, u), on top of the input's (D92); ẋ,
  /// the same solve's, goes to `state_derivative`. No allocation.
  double drive_torque(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                      const Eigen::Ref<const Eigen::VectorXd>& input,
                      Eigen::Ref<Eigen::VectorXd> state_derivative,
                      DynamicsWorkspace& workspace) const;
  /// A state whose θ̇ is the profile's θ̇(0), the rest `state`'s.
  Eigen::VectorXd with_initial_speed(const Eigen::Ref<const Eigen::VectorXd>& state) const;

  bool time_dependent() const override { return true; }
  void derivative_at(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                     const Eigen::Ref<const Eigen::VectorXd>& input,
                     Eigen::Ref<Eigen::VectorXd> state_derivative,
                     DynamicsWorkspace& workspace) const override;
  void state_jacobian_at(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                         const Eigen::Ref<const Eigen::VectorXd>& input,
                         Eigen::Ref<Eigen::MatrixXd> jacobian,
                         DynamicsWorkspace& workspace) const override;
  /// Refused: the driven hub depends on time (derivative_at).
  void derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                  const Eigen::Ref<const Eigen::VectorXd>& input,
                  Eigen::Ref<Eigen::VectorXd> state_derivative,
                  DynamicsWorkspace& workspace) const override;
  /// Refused: the driven hub depends on time (state_jacobian_at).
  void state_jacobian(const Eigen::Ref<const Eigen::VectorXd>& state,
                      const Eigen::Ref<const Eigen::VectorXd>& input,
                      Eigen::Ref<Eigen::MatrixXd> jacobian,
                      DynamicsWorkspace& workspace) const override;
  /// Refused: the torque is not an input of a driven hub.
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& state,
                    Eigen::Ref<Eigen::MatrixXd> input_matrix,
                    DynamicsWorkspace& workspace) const override;

  // The rest is the system's: the same coordinates, energy and frequencies. (The free hub's
  // ω_max bounds the step: locking θ only adds mass to the beam's equations, so the driven
  // system's fastest mode is no faster.)
  DiscretizationMethod method() const override { return system_.method(); }
  const Parameters& parameters() const override { return system_.parameters(); }
  int num_beam_coordinates() const override { return system_.num_beam_coordinates(); }
  int num_blades() const override { return system_.num_blades(); }
  std::unique_ptr<DynamicsWorkspace> make_workspace() const override {
    return system_.make_workspace();
  }
  void trim(double angular_velocity, double climb_rate, bool hold_height, TrimState& trim_state,
            DynamicsWorkspace& workspace) const override {
    system_.trim(angular_velocity, climb_rate, hold_height, trim_state, workspace);
  }
  Eigen::VectorXd generalized_momentum(
      const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return system_.generalized_momentum(state);
  }
  double energy(const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return system_.energy(state);
  }
  double deflection(const Eigen::Ref<const Eigen::VectorXd>& state, double station) const override {
    return system_.deflection(state, station);
  }
  double deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                         double station) const override {
    return system_.deflection_rate(state, station);
  }
  Eigen::VectorXd coordinates_from_shape(
      const std::function<double(double)>& shape) const override {
    return system_.coordinates_from_shape(shape);
  }
  Eigen::VectorXd integral_weights() const override { return system_.integral_weights(); }
  Eigen::VectorXd output_stations() const override { return system_.output_stations(); }
  Eigen::VectorXd natural_frequencies() const override { return system_.natural_frequencies(); }
  double highest_frequency() const override { return system_.highest_frequency(); }

 private:
  const HubBeamSystem& system_;
  SpinProfile profile_;
};

}  // namespace rotorbeam
