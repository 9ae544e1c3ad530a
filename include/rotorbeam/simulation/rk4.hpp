#pragma once
// Time integration (docs/model.md (D43)). Integrators see only the Dynamics interface; the input
// is held constant over each step (zero-order hold).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

/// The time integrators there are (time.integrator in the configuration; docs/integrators.md):
/// classical RK4 at a fixed step; an embedded explicit Runge–Kutta pair with error control
/// (SUNDIALS ARKODE ERKStep, Dormand–Prince 5(4)); variable-order BDF with Newton iterations on
/// the analytic Jacobian (SUNDIALS CVODE).
enum class IntegratorKind { rk4, adaptive, implicit };

/// Every IntegratorKind, in the order messages list them.
inline constexpr std::array kIntegratorKinds{IntegratorKind::rk4, IntegratorKind::adaptive,
                                             IntegratorKind::implicit};

/// "rk4" | "adaptive" | "implicit": the name in configurations, messages and files.
constexpr const char* to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::rk4:
      return "rk4";
    case IntegratorKind::adaptive:
      return "adaptive";
    case IntegratorKind::implicit:
      return "implicit";
  }
  return "?";
}

/// Integrates one Dynamics object, which must outlive it. It owns the workspace of its
/// dynamics' evaluations, so that the dynamics stays const and shareable.
class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  const Dynamics& dynamics() const { return dynamics_; }
  /// Advances `state` from time `time` [s] by one step of `step` [s] with `input` held (the
  /// time matters to a model that depends on it, Dynamics::time_dependent()). No allocation.
  virtual void step(double time, const Eigen::Ref<const Eigen::VectorXd>& input, double step,
                    Eigen::Ref<Eigen::VectorXd> state) = 0;
  /// The same for a model that does not depend on time (std::logic_error for one that does).
  void step(const Eigen::Ref<const Eigen::VectorXd>& input, double step,
            Eigen::Ref<Eigen::VectorXd> state);
  virtual int order() const = 0;
  virtual std::string name() const = 0;
  /// The largest stable step as a multiple of 1/ω_max on the imaginary axis [-].
  virtual double imaginary_axis_stability_limit() const = 0;
  /// The largest step [s] that keeps the dynamics' fastest mode stable:
  /// imaginary_axis_stability_limit() / Dynamics::highest_frequency() (docs/model.md (D44)). Solves
  /// an eigenproblem of the model's size: compute it once.
  double max_stable_step() const;

 protected:
  explicit Integrator(const Dynamics& dynamics) : dynamics_(dynamics) {}

 private:
  const Dynamics& dynamics_;
};

/// Classical fourth-order Runge–Kutta (Kutta 1901; Hairer, Nørsett & Wanner, Solving ODEs I,
/// Table 1.2), Butcher tableau
///    0  |
///   1/2 | 1/2
///   1/2 | 0    1/2
///    1  | 0    0    1
///   ----+-------------------
///       | 1/6  1/3  1/3  1/6
/// Stable on the imaginary axis for |λ Δt| < 2√2.
class RungeKutta4 final : public Integrator {
 public:
  /// Sizes the stages and the dynamics' workspace once (allocates).
  explicit RungeKutta4(const Dynamics& dynamics);
  using Integrator::step;
  void step(double time, const Eigen::Ref<const Eigen::VectorXd>& input, double step,
            Eigen::Ref<Eigen::VectorXd> state) override;
  int order() const override { return 4; }
  std::string name() const override { return to_string(IntegratorKind::rk4); }
  double imaginary_axis_stability_limit() const override;

 private:
  Eigen::VectorXd k1_, k2_, k3_, k4_, stage_;
  std::unique_ptr<DynamicsWorkspace> workspace_;
};

/// A fixed-step integrator of that kind for `dynamics`: rk4 only (the error-controlled ones
/// choose their own steps and live behind simulate(); InputError naming time.integrator).
std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, const Dynamics& dynamics);

}  // namespace rotorbeam
