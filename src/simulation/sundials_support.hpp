#pragma once
// What the ARKODE and CVODE wrappers share: the SUNDIALS context and state vector, the C
// callbacks that forward to an OdeSystem (an exception inside one is kept and rethrown after the
// SUNDIALS call returns: it must not unwind through C), and the error messages SUNDIALS would
// otherwise print to stderr, kept for the RunError instead.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <Eigen/Core>
#include <exception>
#include <string>

#include "error_controlled_integrator.hpp"

namespace rotorbeam::sundials {

inline Eigen::Map<Eigen::VectorXd> as_eigen(N_Vector vector) {
  return {N_VGetArrayPointer(vector), static_cast<Eigen::Index>(N_VGetLength(vector))};
}

/// The part of an integrator that is not ARKODE's or CVODE's.
class IntegratorBase : public ErrorControlledIntegrator {
 public:
  IntegratorBase(OdeSystem& system, const Eigen::Ref<const Eigen::VectorXd>& state);
  ~IntegratorBase() override;
  IntegratorBase(const IntegratorBase&) = delete;
  IntegratorBase& operator=(const IntegratorBase&) = delete;

  const Eigen::VectorXd& state() const override { return state_; }

  // C callbacks; user_data is the IntegratorBase. They return 0, or −1 (unrecoverable) after
  // keeping the exception.
  static int rhs(double time, N_Vector state, N_Vector state_derivative, void* user_data);
  static int roots(double time, N_Vector state, double* values, void* user_data);
  /// The error handler: keeps SUNDIALS' message (the latest) instead of printing it.
  static void keep_message(int code, const char* module, const char* function, char* message,
                           void* user_data);

 protected:
  /// A failed step: rethrows a callback's exception (with the time), else RunError with
  /// SUNDIALS' flag name and message and the time reached.
  [[noreturn]] void fail(const char* flag_name, double time_reached);
  /// Rethrows the exception a callback kept, if any.
  void rethrow_callback_error();

  /// Runs `body`, keeping what it throws.
  template <class Body>
  int guarded(Body&& body) {
    try {
      body();
      return 0;
    } catch (...) {
      callback_error_ = std::current_exception();
      return -1;
    }
  }

  OdeSystem& system_;
  SUNContext context_ = nullptr;
  N_Vector vector_ = nullptr;  ///< SUNDIALS' state: the initial one, then each step's result
  N_Vector output_ = nullptr;  ///< the dense output at a time
  Eigen::VectorXd state_;
  std::string message_;
  std::exception_ptr callback_error_;
};

}  // namespace rotorbeam::sundials
