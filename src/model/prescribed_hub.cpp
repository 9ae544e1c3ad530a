#include "rotorbeam/model/prescribed_hub.hpp"

#include <stdexcept>
#include <string>

namespace rotorbeam {

namespace {
[[noreturn]] void refuse(const char* what) {
  throw std::logic_error(std::string("PrescribedHub::") + what +
                         ": a prescribed hub depends on time and has no torque input; call "
                         "derivative_at / state_jacobian_at");
}
}  // namespace

double PrescribedHub::drive_torque(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                                   const Eigen::Ref<const Eigen::VectorXd>& input,
                                   Eigen::Ref<Eigen::VectorXd> state_derivative,
                                   DynamicsWorkspace& workspace) const {
  return system_.driven_derivative(state, input, profile_.at(time).angular_acceleration,
                                   state_derivative, workspace);
}

Eigen::VectorXd PrescribedHub::with_initial_speed(
    const Eigen::Ref<const Eigen::VectorXd>& state) const {
  Eigen::VectorXd result = state;
  result[state_index::kAngularVelocity] = profile_.at(0.0).angular_velocity;
  return result;
}

void PrescribedHub::derivative_at(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                                  const Eigen::Ref<const Eigen::VectorXd>& input,
                                  Eigen::Ref<Eigen::VectorXd> state_derivative,
                                  DynamicsWorkspace& workspace) const {
  system_.driven_derivative(state, input, profile_.at(time).angular_acceleration, state_derivative,
                            workspace);
}

void PrescribedHub::state_jacobian_at(double /*time*/,
                                      const Eigen::Ref<const Eigen::VectorXd>& state,
                                      const Eigen::Ref<const Eigen::VectorXd>& input,
                                      Eigen::Ref<Eigen::MatrixXd> jacobian,
                                      DynamicsWorkspace& workspace) const {
  // θ̈(t) does not depend on the state (D93).
  system_.driven_state_jacobian(state, input, jacobian, workspace);
}

void PrescribedHub::derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                               const Eigen::Ref<const Eigen::VectorXd>&,
                               Eigen::Ref<Eigen::VectorXd>, DynamicsWorkspace&) const {
  refuse("derivative");
}

void PrescribedHub::state_jacobian(const Eigen::Ref<const Eigen::VectorXd>&,
                                   const Eigen::Ref<const Eigen::VectorXd>&,
                                   Eigen::Ref<Eigen::MatrixXd>, DynamicsWorkspace&) const {
  refuse("state_jacobian");
}

void PrescribedHub::input_matrix(const Eigen::Ref<const Eigen::VectorXd>&,
                                 Eigen::Ref<Eigen::MatrixXd>, DynamicsWorkspace&) const {
  refuse("input_matrix");
}

}  // namespace rotorbeam
