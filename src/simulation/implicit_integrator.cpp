// time.integrator = "implicit": SUNDIALS CVODE, variable-order variable-step BDF with Newton
// iterations on the OdeSystem's analytic Jacobian, and CVODE's own dense output. The Newton
// matrix I − γJ is solved by the structured solver (structured_newton_solver.hpp, a custom
// SUNLinearSolver) when the system gives its Jacobian's pieces, else by SUNDIALS' dense LU
// (docs/integrators.md, "the structured linear solver").

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <stdexcept>

#include "structured_newton_solver.hpp"
#include "sundials_support.hpp"

namespace rotorbeam {

namespace {

class ImplicitIntegrator final : public sundials::IntegratorBase {
 public:
  ImplicitIntegrator(OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                     double rtol, double atol)
      : IntegratorBase(system, state) {
    memory_ = CVodeCreate(CV_BDF, context_);
    if (memory_ == nullptr) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(memory_, &IntegratorBase::rhs, time, vector_), "CVodeInit");
    check(CVodeSetUserData(memory_, this), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(memory_, &IntegratorBase::keep_message, this),
          "CVodeSetErrHandlerFn");
    check(CVodeSStolerances(memory_, rtol, atol), "CVodeSStolerances");
    const auto n = static_cast<sunindextype>(system.size());
    // CVODE keeps J in a dense matrix in either case (O(n²), cheap next to an O(n³) LU).
    matrix_ = SUNDenseMatrix(n, n, context_);
    structured_ = system.has_force_jacobian();
    solver_ = structured_ ? make_structured_solver() : SUNLinSol_Dense(vector_, matrix_, context_);
    if (matrix_ == nullptr || solver_ == nullptr) throw std::bad_alloc();
    check(CVodeSetLinearSolver(memory_, solver_, matrix_), "CVodeSetLinearSolver");
    if (structured_) {
      check(CVodeSetLinSysFn(memory_, &ImplicitIntegrator::linear_system), "CVodeSetLinSysFn");
    } else {
      check(CVodeSetJacFn(memory_, &ImplicitIntegrator::jacobian), "CVodeSetJacFn");
    }
    if (system.num_roots() > 0) {
      check(CVodeRootInit(memory_, system.num_roots(), &IntegratorBase::roots), "CVodeRootInit");
    }
  }
  ~ImplicitIntegrator() override {
    CVodeFree(&memory_);
    SUNLinSolFree(solver_);
    SUNMatDestroy(matrix_);
  }

  void restart(double time, const Eigen::Ref<const Eigen::VectorXd>& state) override {
    base_ = statistics();
    sundials::as_eigen(vector_) = state;
    state_ = state;
    check(CVodeReInit(memory_, time, vector_), "CVodeReInit");
    offset_ = counters();
  }

  StepOutcome step(double stop_time) override {
    check(CVodeSetStopTime(memory_, stop_time), "CVodeSetStopTime");
    double reached = 0.0;
    const int flag = CVode(memory_, stop_time, vector_, &reached, CV_ONE_STEP);
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);
      const std::string text = name != nullptr ? name : "CVODE error";
      free(name);
      double current = reached;
      CVodeGetCurrentTime(memory_, &current);
      fail(text.c_str(), current);
    }
    rethrow_callback_error();
    state_ = sundials::as_eigen(vector_);
    return {reached, flag == CV_ROOT_RETURN};
  }

  void interpolate(double time, Eigen::Ref<Eigen::VectorXd> state) override {
    const int flag = CVodeGetDky(memory_, time, 0, output_);
    state = sundials::as_eigen(output_);
    if (flag != CV_SUCCESS) throw std::logic_error("CVodeGetDky: time outside the last step");
  }

  IntegratorStatistics statistics() const override {
    const IntegratorStatistics now = counters();
    return {base_.steps + now.steps - offset_.steps,
            base_.rejected_steps + now.rejected_steps - offset_.rejected_steps,
            base_.rhs_evaluations + now.rhs_evaluations - offset_.rhs_evaluations,
            base_.jacobian_evaluations + now.jacobian_evaluations - offset_.jacobian_evaluations};
  }

 private:
  static int jacobian(double time, N_Vector state, N_Vector, SUNMatrix jacobian, void* user_data,
                      N_Vector, N_Vector, N_Vector) {
    auto& self = *static_cast<ImplicitIntegrator*>(user_data);
    const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(jacobian));
    // SUNDIALS' dense matrix is column-major and contiguous, as Eigen's.
    Eigen::Map<Eigen::MatrixXd> j(SUNDenseMatrix_Data(jacobian), n, n);
    return self.guarded([&] { self.system_.jacobian(time, sundials::as_eigen(state), j); });
  }

  // The structured solver: CVODE's linear-system function (in place of its own, which would copy
  // and scale a dense I − γJ at every setup, O(N²)) renews the Jacobian's pieces when CVODE asks
  // for a new J (jok false; the dense matrix is only scratch for state_jacobian) and keeps γ;
  // the solver below factors at setup and solves per Newton iteration.
  static int linear_system(double time, N_Vector state, N_Vector, SUNMatrix matrix,
                           sunbooleantype jok, sunbooleantype* jcur, double gamma, void* user_data,
                           N_Vector, N_Vector, N_Vector) {
    auto& self = *static_cast<ImplicitIntegrator*>(user_data);
    self.gamma_ = gamma;
    *jcur = jok ? SUNFALSE : SUNTRUE;
    if (jok) return 0;
    const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(matrix));
    Eigen::Map<Eigen::MatrixXd> j(SUNDenseMatrix_Data(matrix), n, n);
    return self.guarded([&] {
      self.system_.force_jacobian(time, sundials::as_eigen(state), j, self.parts_);
      self.newton_.set_jacobian(self.parts_);
    });
  }

  // The structured solver as a SUNLinearSolver of the matrix-based ("direct") kind.
  SUNLinearSolver make_structured_solver() {
    SUNLinearSolver solver = SUNLinSolNewEmpty(context_);
    if (solver == nullptr) return nullptr;
    solver->content = this;
    solver->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    solver->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    solver->ops->setup = [](SUNLinearSolver s, SUNMatrix) {
      auto& self = *static_cast<ImplicitIntegrator*>(s->content);
      // A singular matrix is recoverable: CVODE retries with a smaller step.
      return self.newton_.factor(self.gamma_) ? 0 : SUNLS_LUFACT_FAIL;
    };
    solver->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, double) {
      auto& self = *static_cast<ImplicitIntegrator*>(s->content);
      self.newton_.solve(sundials::as_eigen(b), sundials::as_eigen(x));
      return 0;
    };
    solver->ops->free = [](SUNLinearSolver s) {
      s->content = nullptr;
      SUNLinSolFreeEmpty(s);
      return 0;
    };
    return solver;
  }
  IntegratorStatistics counters() const {
    long steps = 0, failures = 0, evaluations = 0, jacobians = 0;
    CVodeGetNumSteps(memory_, &steps);
    CVodeGetNumErrTestFails(memory_, &failures);
    CVodeGetNumRhsEvals(memory_, &evaluations);
    CVodeGetNumJacEvals(memory_, &jacobians);
    return {steps, failures, evaluations, jacobians};
  }
  static void check(int flag, const char* function) {
    if (flag < 0) throw std::runtime_error(std::string(function) + " failed");
  }

  bool structured_ = false;  // the structured solver, not the dense LU
  ForceJacobian parts_;      // the last Jacobian's pieces
  double gamma_ = 0.0;       // γ of the Newton matrix being set up
  StructuredNewtonSolver newton_;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  IntegratorStatistics base_, offset_;  // counters before the last restart, and after it
};

}  // namespace

std::unique_ptr<ErrorControlledIntegrator> make_implicit_integrator(
    OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state, double rtol,
    double atol) {
  return std::make_unique<ImplicitIntegrator>(system, time, state, rtol, atol);
}

std::unique_ptr<ErrorControlledIntegrator> make_error_controlled_integrator(
    const TimeOptions& options, OdeSystem& system, double time,
    const Eigen::Ref<const Eigen::VectorXd>& state) {
  switch (options.integrator) {
    case IntegratorKind::adaptive:
      return make_adaptive_integrator(system, time, state, options.rtol, options.atol);
    case IntegratorKind::implicit:
      return make_implicit_integrator(system, time, state, options.rtol, options.atol);
    case IntegratorKind::rk4:
      break;
  }
  throw std::invalid_argument("make_error_controlled_integrator: rk4 is not error-controlled");
}

}  // namespace rotorbeam
