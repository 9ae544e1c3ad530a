// time.integrator = "adaptive": SUNDIALS ARKODE's ERKStep with the Dormand–Prince 5(4) pair
// (Dormand & Prince 1980; 7 stages, first-same-as-last), local error control on
// rtol |x_i| + atol, and ARKODE's Hermite dense output between steps (docs/integrators.md).

#include <arkode/arkode_erkstep.h>

#include <stdexcept>

#include "sundials_support.hpp"

namespace rotorbeam {

namespace {

class AdaptiveIntegrator final : public sundials::IntegratorBase {
 public:
  AdaptiveIntegrator(OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                     double rtol, double atol)
      : IntegratorBase(system, state) {
    memory_ = ERKStepCreate(&IntegratorBase::rhs, time, vector_, context_);
    if (memory_ == nullptr) throw std::runtime_error("ERKStepCreate failed");
    check(ERKStepSetUserData(memory_, this), "ERKStepSetUserData");
    check(ERKStepSetErrHandlerFn(memory_, &IntegratorBase::keep_message, this),
          "ERKStepSetErrHandlerFn");
    check(ERKStepSetTableNum(memory_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSStolerances(memory_, rtol, atol), "ERKStepSStolerances");
    if (system.num_roots() > 0) {
      check(ERKStepRootInit(memory_, system.num_roots(), &IntegratorBase::roots),
            "ERKStepRootInit");
    }
  }
  ~AdaptiveIntegrator() override { ERKStepFree(&memory_); }

  void restart(double time, const Eigen::Ref<const Eigen::VectorXd>& state) override {
    base_ = statistics();
    sundials::as_eigen(vector_) = state;
    state_ = state;
    check(ERKStepReset(memory_, time, vector_), "ERKStepReset");
    offset_ = counters();
  }

  StepOutcome step(double stop_time) override {
    check(ERKStepSetStopTime(memory_, stop_time), "ERKStepSetStopTime");
    double reached = 0.0;
    const int flag = ERKStepEvolve(memory_, stop_time, vector_, &reached, ARK_ONE_STEP);
    if (flag < 0) {
      char* name = ERKStepGetReturnFlagName(flag);
      const std::string text = name != nullptr ? name : "ARKODE error";
      free(name);
      double current = reached;
      ERKStepGetCurrentTime(memory_, &current);
      fail(text.c_str(), current);
    }
    rethrow_callback_error();
    state_ = sundials::as_eigen(vector_);
    return {reached, flag == ARK_ROOT_RETURN};
  }

  void interpolate(double time, Eigen::Ref<Eigen::VectorXd> state) override {
    const int flag = ERKStepGetDky(memory_, time, 0, output_);
    state = sundials::as_eigen(output_);
    if (flag != ARK_SUCCESS) throw std::logic_error("ERKStepGetDky: time outside the last step");
  }

  IntegratorStatistics statistics() const override {
    const IntegratorStatistics now = counters();
    return {base_.steps + now.steps - offset_.steps,
            base_.rejected_steps + now.rejected_steps - offset_.rejected_steps,
            base_.rhs_evaluations + now.rhs_evaluations - offset_.rhs_evaluations, 0};
  }

 private:
  IntegratorStatistics counters() const {
    long steps = 0, failures = 0, evaluations = 0;
    ERKStepGetNumSteps(memory_, &steps);
    ERKStepGetNumErrTestFails(memory_, &failures);
    ERKStepGetNumRhsEvals(memory_, &evaluations);
    return {steps, failures, evaluations, 0};
  }
  static void check(int flag, const char* function) {
    if (flag < 0) throw std::runtime_error(std::string(function) + " failed");
  }

  void* memory_ = nullptr;
  IntegratorStatistics base_, offset_;  // counters before the last restart, and after it
};

}  // namespace

std::unique_ptr<ErrorControlledIntegrator> make_adaptive_integrator(
    OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state, double rtol,
    double atol) {
  return std::make_unique<AdaptiveIntegrator>(system, time, state, rtol, atol);
}

}  // namespace rotorbeam
