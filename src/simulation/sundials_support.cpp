#include "sundials_support.hpp"

#include <stdexcept>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam::sundials {

IntegratorBase::IntegratorBase(OdeSystem& system, const Eigen::Ref<const Eigen::VectorXd>& state)
    : system_(system), state_(state) {
  if (state.size() != system.size()) {
    throw std::invalid_argument("error-controlled integrator: the state is not the system's size");
  }
  if (SUNContext_Create(nullptr, &context_) != 0) {
    throw std::runtime_error("SUNContext_Create failed");
  }
  vector_ = N_VNew_Serial(system.size(), context_);
  output_ = N_VNew_Serial(system.size(), context_);
  if (vector_ == nullptr || output_ == nullptr) {
    if (vector_ != nullptr) N_VDestroy(vector_);
    if (output_ != nullptr) N_VDestroy(output_);
    SUNContext_Free(&context_);
    throw std::bad_alloc();
  }
  as_eigen(vector_) = state;
}

IntegratorBase::~IntegratorBase() {
  N_VDestroy(vector_);
  N_VDestroy(output_);
  SUNContext_Free(&context_);
}

int IntegratorBase::rhs(double time, N_Vector state, N_Vector state_derivative, void* user_data) {
  auto& self = *static_cast<IntegratorBase*>(user_data);
  return self.guarded([&] { self.system_.rhs(time, as_eigen(state), as_eigen(state_derivative)); });
}

int IntegratorBase::roots(double time, N_Vector state, double* values, void* user_data) {
  auto& self = *static_cast<IntegratorBase*>(user_data);
  return self.guarded([&] {
    self.system_.roots(time, as_eigen(state),
                       Eigen::Map<Eigen::VectorXd>(values, self.system_.num_roots()));
  });
}

void IntegratorBase::keep_message(int, const char* module, const char* function, char* message,
                                  void* user_data) {
  auto& self = *static_cast<IntegratorBase*>(user_data);
  self.message_ = std::string(module) + "/" + function + ": " + message;
}

void IntegratorBase::rethrow_callback_error() {
  if (callback_error_) {
    std::exception_ptr error = callback_error_;
    callback_error_ = nullptr;
    std::rethrow_exception(error);
  }
}

void IntegratorBase::fail(const char* flag_name, double time_reached) {
  rethrow_callback_error();
  throw RunError("the time integrator failed at t = " + format_seconds(time_reached) + " (" +
                 flag_name + (message_.empty() ? std::string() : ": " + message_) +
                 "); loosen time.rtol / time.atol, or use another time.integrator");
}

}  // namespace rotorbeam::sundials
