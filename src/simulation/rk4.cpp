#include "rotorbeam/simulation/rk4.hpp"

#include <numbers>
#include <stdexcept>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

double Integrator::max_stable_step() const {
  return imaginary_axis_stability_limit() / dynamics_.highest_frequency();
}

RungeKutta4::RungeKutta4(const Dynamics& dynamics)
    : Integrator(dynamics),
      k1_(dynamics.num_states()),
      k2_(dynamics.num_states()),
      k3_(dynamics.num_states()),
      k4_(dynamics.num_states()),
      stage_(dynamics.num_states()),
      workspace_(dynamics.make_workspace()) {}

void Integrator::step(const Eigen::Ref<const Eigen::VectorXd>& input, double step,
                      Eigen::Ref<Eigen::VectorXd> state) {
  if (dynamics_.time_dependent()) {
    throw std::logic_error(name() + " step: this model depends on time; pass the step's time");
  }
  this->step(0.0, input, step, state);
}

void RungeKutta4::step(double time, const Eigen::Ref<const Eigen::VectorXd>& input, double step,
                       Eigen::Ref<Eigen::VectorXd> state) {
  const Dynamics& f = dynamics();
  DynamicsWorkspace& workspace = *workspace_;
  const double middle = time + 0.5 * step;
  f.derivative_at(time, state, input, k1_, workspace);
  stage_ = state + (0.5 * step) * k1_;
  f.derivative_at(middle, stage_, input, k2_, workspace);
  stage_ = state + (0.5 * step) * k2_;
  f.derivative_at(middle, stage_, input, k3_, workspace);
  stage_ = state + step * k3_;
  f.derivative_at(time + step, stage_, input, k4_, workspace);
  state += (step / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

double RungeKutta4::imaginary_axis_stability_limit() const { return 2.0 * std::numbers::sqrt2; }

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, const Dynamics& dynamics) {
  switch (kind) {
    case IntegratorKind::rk4:
      return std::make_unique<RungeKutta4>(dynamics);
    case IntegratorKind::adaptive:
    case IntegratorKind::implicit:
      throw InputError(std::string("time.integrator = \"") + to_string(kind) +
                       "\": only \"rk4\" steps at a fixed step here (this caller steps the "
                       "model itself); use \"rk4\"");
  }
  throw std::invalid_argument("make_integrator: not an IntegratorKind");
}

}  // namespace rotorbeam
