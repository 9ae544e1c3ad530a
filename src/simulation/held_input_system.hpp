#pragma once
// The OdeSystem of the error-controlled time loops (error_controlled_loop.cpp,
// held_input_stepper.cpp): ẋ = f(x, u) of a Dynamics with the input held, its Jacobian (with
// the structured solver's pieces for finite differences), and the deflection-limit roots.

#include <memory>

#include "error_controlled_integrator.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

/// ẋ = f(x, u) with the input held, its Jacobian, and the roots v(L) − limit, v(L) + limit.
class HeldInputSystem final : public OdeSystem {
 public:
  HeldInputSystem(const Dynamics& dynamics, const Eigen::VectorXd& input, double deflection_limit)
      : dynamics_(dynamics),
        input_(input),
        workspace_(dynamics.make_workspace()),
        length_(dynamics.parameters().length),
        limit_(deflection_limit) {
    // The structured Newton solver pays on the finite differences' banded beam blocks; the
    // assumed modes' few dense ones keep the dense LU.
    // A time-dependent model (a driven hub) keeps the dense path: its Jacobian is the
    // driven one (docs/model.md (D93)), not the free hub's pieces.
    const auto* system = dynamic_cast<const HubBeamSystem*>(&dynamics);
    if (system != nullptr && !dynamics.time_dependent() &&
        dynamics.method() == DiscretizationMethod::finite_difference)
      structured_ = system;
  }
  int size() const override { return dynamics_.num_states(); }
  void rhs(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
           Eigen::Ref<Eigen::VectorXd> state_derivative) override {
    dynamics_.derivative_at(time, state, input_, state_derivative, *workspace_);
  }
  void jacobian(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                Eigen::Ref<Eigen::MatrixXd> jacobian) override {
    dynamics_.state_jacobian_at(time, state, input_, jacobian, *workspace_);
  }
  bool has_force_jacobian() const override { return structured_ != nullptr; }
  void force_jacobian(double, const Eigen::Ref<const Eigen::VectorXd>& state,
                      Eigen::Ref<Eigen::MatrixXd> jacobian, ForceJacobian& parts) override {
    structured_->force_jacobian(state, input_, jacobian, parts, *workspace_);
  }
  int num_roots() const override { return 2; }
  void roots(double, const Eigen::Ref<const Eigen::VectorXd>& state,
             Eigen::Ref<Eigen::VectorXd> values) override {
    const double tip = dynamics_.deflection(state, length_);  // [m]
    values << tip - limit_, tip + limit_;
  }

 private:
  const Dynamics& dynamics_;
  const HubBeamSystem* structured_ = nullptr;  // the dynamics, if it has a structured Jacobian
  const Eigen::VectorXd& input_;  // the held input, changed by the loop between samples
  std::unique_ptr<DynamicsWorkspace> workspace_;
  double length_;  // [m]
  double limit_;   // [m]
};

}  // namespace rotorbeam
