// The time loop must not allocate (STYLE.md, "a const model and a separate state";
// dynamics.hpp and rk4.hpp promise "No allocation"): Dynamics::derivative and
// RungeKutta4::step are called 1000 times on a realistic state, for finite differences
// (N = 21, 81) and assumed modes (n = 1, 20), and no heap allocation may happen. The scratch
// lives in a DynamicsWorkspace, allocated once by Dynamics::make_workspace() (the
// integrator's in its constructor), so the calls that take one must not allocate either:
// Dynamics::state_jacobian and Dynamics::input_matrix (the SDRE update's), too.
//
// Two independent checks:
//  1. Eigen's EIGEN_RUNTIME_NO_MALLOC with set_is_malloc_allowed(false) around the calls.
//     It fires only in code compiled with the macro, i.e. Eigen templates instantiated in
//     this file; the rotorbeam library is compiled without it. eigen_assert is made to
//     abort even in Release (NDEBUG), so a violation here is never silent.
//  2. Global counting of every heap allocation of the process: all replaceable
//     operator new/delete overloads (plain, array, nothrow, aligned, sized) AND the C
//     allocator (malloc, calloc, realloc, memalign, posix_memalign, aligned_alloc, valloc,
//     pvalloc), forwarded to glibc's __libc_* entry points. The C allocator matters: Eigen
//     allocates with std::malloc (Eigen::internal::aligned_malloc), not with operator new,
//     so counting operator new alone would miss every Eigen temporary in library code.
//     Positive controls below show that both counters see allocations made inside the
//     library, not only in this file.
//
// Under AddressSanitizer (ROTORBEAM_SANITIZE) the sanitizer owns the allocator, so the
// replacements are compiled out and the counting tests are skipped.

#define EIGEN_RUNTIME_NO_MALLOC
#include <cstdio>
#include <cstdlib>

[[noreturn]] inline void rotorbeam_test_eigen_assert_failed(const char* condition, const char* file,
                                                            int line) {
  std::fprintf(stderr, "eigen_assert failed: %s (%s:%d)\n", condition, file, line);
  std::abort();
}
#define eigen_assert(condition)                                                           \
  do {                                                                                    \
    if (!(condition)) rotorbeam_test_eigen_assert_failed(#condition, __FILE__, __LINE__); \
  } while (false)

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <memory>
#include <new>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>

#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"
#include "rotorbeam/model/prescribed_hub.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"
#include "test_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define ROTORBEAM_COUNT_ALLOCATIONS 0
#else
#define ROTORBEAM_COUNT_ALLOCATIONS 1
#endif

// ---------------------------------------------------------------------------------------------
// Counting allocators.
namespace {
std::atomic<long long> operator_new_count{0};  // calls of any operator new
std::atomic<long long> c_allocation_count{0};  // calls of malloc & co. (incl. realloc)
}  // namespace

#if ROTORBEAM_COUNT_ALLOCATIONS
extern "C" {
// glibc's own entry points (exported by libc.so.6 since GLIBC_2.2.5).
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** result, std::size_t alignment, std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *result = pointer;
  return 0;
}
void* valloc(std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  c_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_pvalloc(size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}  // extern "C"

namespace {
void* counted_new(std::size_t size) {
  operator_new_count.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (void* pointer = __libc_malloc(size)) return pointer;
  throw std::bad_alloc();
}
void* counted_aligned_new(std::size_t size, std::align_val_t alignment) {
  operator_new_count.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (void* pointer = __libc_memalign(static_cast<std::size_t>(alignment), size)) return pointer;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_aligned_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_aligned_new(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_new(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* pointer) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, const std::nothrow_t&) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, const std::nothrow_t&) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::size_t, std::align_val_t) noexcept {
  __libc_free(pointer);
}
void operator delete[](void* pointer, std::size_t, std::align_val_t) noexcept {
  __libc_free(pointer);
}
void operator delete(void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  __libc_free(pointer);
}
void operator delete[](void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  __libc_free(pointer);
}
#endif  // ROTORBEAM_COUNT_ALLOCATIONS

// ---------------------------------------------------------------------------------------------
namespace rotorbeam {
namespace {

constexpr int kCalls = 1000;

/// Allocations (operator new, C allocator) seen so far by the whole process.
struct AllocationCount {
  long long operator_new = 0;
  long long c_allocator = 0;
  static AllocationCount now() {
    return {operator_new_count.load(std::memory_order_relaxed),
            c_allocation_count.load(std::memory_order_relaxed)};
  }
  AllocationCount since(const AllocationCount& before) const {
    return {operator_new - before.operator_new, c_allocator - before.c_allocator};
  }
};

/// Eigen's runtime check switched off for the lifetime of the guard.
class NoEigenMalloc {
 public:
  NoEigenMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoEigenMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  NoEigenMalloc(const NoEigenMalloc&) = delete;
  NoEigenMalloc& operator=(const NoEigenMalloc&) = delete;
};

struct Case {
  DiscretizationMethod method;
  int size;                 ///< N nodes or n modes
  bool stiffening = false;  ///< centrifugal stiffening (docs/model.md §11)
  /// Blade elements with this inflow (docs/model.md §13); unset: the paper's flat plate.
  std::optional<InflowKind> inflow = std::nullopt;
  /// A tapered, twisted blade table along the span (docs/model.md (D105)–(D107)), with a
  /// polar per station (the one-station code) when `station_polars`.
  bool sections = false;
  bool station_polars = false;
  /// A tapered table of properties with 2 % structural damping (docs/model.md (D81)–(D89)).
  bool table = false;
};

void PrintTo(const Case& c, std::ostream* out) {
  *out << to_string(c.method) << ", " << c.size << (c.stiffening ? ", stiffened" : "");
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return (info.param.method == DiscretizationMethod::finite_difference ? "FiniteDifferenceN"
                                                                       : "AssumedModesN") +
         std::to_string(info.param.size) + (info.param.stiffening ? "Stiffened" : "") +
         (info.param.inflow ? std::string("BladeElement") + to_string(*info.param.inflow) : "") +
         (info.param.sections ? "Sections" : "") + (info.param.station_polars ? "Polars" : "") +
         (info.param.table ? "TaperedDamped" : "");
}

std::unique_ptr<HubBeamSystem> make_system(const Case& c) {
  Parameters parameters = testing::paper_parameters();  // α = 5°, air on (paper Table 1)
  parameters.centrifugal_stiffening = c.stiffening;
  if (c.table) {
    auto table = std::make_shared<SectionProperties>(SectionProperties::uniform(
        parameters.mass_per_length(), parameters.bending_stiffness(), parameters.chord));
    table->mass_per_length.back() *= 0.5;
    table->flatwise_stiffness.back() *= 0.4;
    parameters.sections = table;
    parameters.damping_ratio = 0.02;
  }
  DiscretizationOptions options = testing::paper_discretization();
  options.method = c.method;
  if (c.method == DiscretizationMethod::finite_difference) {
    options.nodes = c.size;
  } else {
    options.modes = c.size;
  }
  if (c.inflow) {
    options.aerodynamics = AerodynamicsKind::blade_element;
    options.blade_element.inflow = *c.inflow;
    options.blade_element.num_blades = 3;  // the N_b-blade hub terms too (docs/model.md (D74))
    options.polar = std::make_shared<LinearPolar>(5.73, 0.0, 0.01, 0.0, 1.0);
  }
  if (c.sections) {
    SpanwiseSections& s = options.blade_element.sections;
    s.span_fraction = {0.0, 0.3, 0.7, 1.0};
    s.chord = {0.035, 0.03, 0.022, 0.015};  // [m]
    s.twist = {0.06, 0.03, 0.0, -0.02};     // [rad]
    if (c.station_polars) {
      s.polars = {std::make_shared<LinearPolar>(6.0, 0.0, 0.01, 0.0, 1.0), nullptr, nullptr,
                  std::make_shared<LinearPolar>(5.5, 0.0, 0.012, 0.0, 1.2)};
    }
  }
  return make_discretization(parameters, options);
}

/// Spinning at 80 rad/s, deflected, vibrating, climbing: every term of f(x, u) is active.
Eigen::VectorXd realistic_state(const Dynamics& dynamics) {
  const double length = dynamics.parameters().length;
  const double tip = default_tip_deflection(dynamics.parameters().angle_of_attack);
  const Eigen::VectorXd coordinates = dynamics.coordinates_from_shape([&](double x) {
    return tip * uniform_load_shape(x, length) +
           0.004 * std::sin(2.0 * std::numbers::pi * x / length) * x / length;
  });
  const Eigen::VectorXd velocities = dynamics.coordinates_from_shape([&](double x) {
    return 0.8 * uniform_load_shape(x, length) -
           0.5 * std::sin(3.0 * std::numbers::pi * x / length) * x / length;
  });
  Eigen::VectorXd state(dynamics.num_states());
  state[state_index::kHeight] = 0.5;
  state[state_index::kClimbRate] = 0.2;
  state[state_index::kAngle] = 1.0;
  state[state_index::kAngularVelocity] = 80.0;
  for (int k = 0; k < dynamics.num_beam_coordinates(); ++k) {
    state[state_index::beam_coordinate(k)] = coordinates[k];
    state[state_index::beam_velocity(k)] = velocities[k];
  }
  return state;
}

Eigen::VectorXd trim_input(const Dynamics& dynamics) {
  TrimState trim;
  dynamics.trim(80.0, 0.0, false, trim, *dynamics.make_workspace());
  Eigen::VectorXd input(input_index::kCount);
  input << 0.0, trim.torque;
  return input;
}

class NoAllocationTest : public ::testing::TestWithParam<Case> {};

TEST_P(NoAllocationTest, DerivativeDoesNotAllocate) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd state = realistic_state(dynamics);
  const Eigen::VectorXd input = trim_input(dynamics);
  Eigen::VectorXd state_derivative(dynamics.num_states());
  const std::unique_ptr<DynamicsWorkspace> workspace = dynamics.make_workspace();
  dynamics.derivative(state, input, state_derivative, *workspace);  // warm-up, outside the count
  const Eigen::VectorXd first = state_derivative;

  const AllocationCount before = AllocationCount::now();
  {
    NoEigenMalloc guard;
    for (int call = 0; call < kCalls; ++call) {
      dynamics.derivative(state, input, state_derivative, *workspace);
    }
  }
  const AllocationCount allocated = AllocationCount::now().since(before);

  ASSERT_TRUE(state_derivative.allFinite());
  if (GetParam().inflow && *GetParam().inflow != InflowKind::none) {
    // The inflow solves start from the last evaluation's answer (the workspace's warm start,
    // docs/model.md (D70)): the same to the solvers' tolerances, not bit for bit.
    EXPECT_LE((state_derivative - first).cwiseAbs().maxCoeff(), 1e-11 * first.cwiseAbs().maxCoeff())
        << "derivative() depends on the workspace's history beyond the inflow's tolerance";
  } else {
    EXPECT_EQ(state_derivative, first) << "derivative() is not a pure function of (x, u)";
  }
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  EXPECT_EQ(allocated.operator_new, 0)
      << "operator new calls in " << kCalls << " derivative() calls";
  EXPECT_EQ(allocated.c_allocator, 0)
      << "malloc-family calls in " << kCalls << " derivative() calls";
}

// The SDRE update evaluates these on its model in the controller's workspace (3 Jacobians
// for the secant coefficient and one input matrix per update).
TEST_P(NoAllocationTest, StateJacobianAndInputMatrixDoNotAllocate) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd state = realistic_state(dynamics);
  const Eigen::VectorXd input = trim_input(dynamics);
  Eigen::MatrixXd jacobian(dynamics.num_states(), dynamics.num_states());
  Eigen::MatrixXd input_matrix(dynamics.num_states(), input_index::kCount);
  const std::unique_ptr<DynamicsWorkspace> workspace = dynamics.make_workspace();
  dynamics.state_jacobian(state, input, jacobian, *workspace);  // warm-up, outside the count
  dynamics.input_matrix(state, input_matrix, *workspace);
  const Eigen::MatrixXd first_jacobian = jacobian;
  const Eigen::MatrixXd first_input_matrix = input_matrix;

  constexpr int kJacobianCalls = 100;  // each is n + 2 arrow solves
  const AllocationCount before = AllocationCount::now();
  {
    NoEigenMalloc guard;
    for (int call = 0; call < kJacobianCalls; ++call) {
      dynamics.state_jacobian(state, input, jacobian, *workspace);
      dynamics.input_matrix(state, input_matrix, *workspace);
    }
  }
  const AllocationCount allocated = AllocationCount::now().since(before);

  ASSERT_TRUE(jacobian.allFinite());
  ASSERT_TRUE(input_matrix.allFinite());
  if (GetParam().inflow && *GetParam().inflow != InflowKind::none) {
    EXPECT_LE((jacobian - first_jacobian).cwiseAbs().maxCoeff(),
              1e-11 * first_jacobian.cwiseAbs().maxCoeff())
        << "state_jacobian() depends on the workspace's history beyond the inflow's tolerance";
  } else {
    EXPECT_EQ(jacobian, first_jacobian) << "state_jacobian() is not a pure function of (x, u)";
  }
  EXPECT_EQ(input_matrix, first_input_matrix) << "input_matrix() is not a pure function of x";
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  EXPECT_EQ(allocated.operator_new, 0)
      << "operator new calls in " << kJacobianCalls << " state_jacobian() + input_matrix() calls";
  EXPECT_EQ(allocated.c_allocator, 0)
      << "malloc-family calls in " << kJacobianCalls << " state_jacobian() + input_matrix() calls";
}

TEST_P(NoAllocationTest, RungeKutta4StepDoesNotAllocate) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  Eigen::VectorXd state = realistic_state(dynamics);
  const Eigen::VectorXd input = trim_input(dynamics);
  RungeKutta4 integrator(dynamics);  // allocates its stages and the dynamics' workspace
  const double step = resolve_timing(dynamics, integrator, TimeOptions{}).step;  // the run default
  integrator.step(input, step, state);  // warm-up, outside the count

  const AllocationCount before = AllocationCount::now();
  {
    NoEigenMalloc guard;
    for (int call = 0; call < kCalls; ++call) integrator.step(input, step, state);
  }
  const AllocationCount allocated = AllocationCount::now().since(before);

  ASSERT_TRUE(state.allFinite()) << "1000 RK4 steps of " << step << " s diverged";
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  EXPECT_EQ(allocated.operator_new, 0) << "operator new calls in " << kCalls << " RK4 steps";
  EXPECT_EQ(allocated.c_allocator, 0) << "malloc-family calls in " << kCalls << " RK4 steps";
}

// The whole time loop: simulate() allocates its integrator (with the workspace), state vectors
// and summary up front, and nothing per step: 10 and 1000 steps of an open-loop run (a
// controller that does not allocate, a recorder that keeps nothing) allocate alike.
// A driven hub (docs/model.md (D91)–(D93)): its RK4 step, the driven Jacobian and the drive
// torque allocate nothing either.
TEST_P(NoAllocationTest, DrivenHubDoesNotAllocate) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const PrescribedHub driven(*system, SpinProfile::spin_up(80.0, 1.0));
  Eigen::VectorXd state = realistic_state(driven);
  const Eigen::VectorXd input = Eigen::VectorXd::Zero(input_index::kCount);
  RungeKutta4 integrator(driven);
  const auto workspace = driven.make_workspace();
  Eigen::VectorXd derivative(driven.num_states());
  Eigen::MatrixXd jacobian(driven.num_states(), driven.num_states());
  const double step = resolve_timing(driven, integrator, TimeOptions{}).step;
  integrator.step(0.0, input, step, state);  // warm-up, outside the count
  driven.state_jacobian_at(0.0, state, input, jacobian, *workspace);

  double torque = 0.0;
  const AllocationCount before = AllocationCount::now();
  {
    NoEigenMalloc guard;
    for (int call = 0; call < kCalls; ++call) {
      integrator.step(call * step, input, step, state);
      torque += driven.drive_torque(call * step, state, input, derivative, *workspace);
    }
    driven.state_jacobian_at(0.5, state, input, jacobian, *workspace);
  }
  const AllocationCount allocated = AllocationCount::now().since(before);

  ASSERT_TRUE(state.allFinite() && std::isfinite(torque));
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  EXPECT_EQ(allocated.operator_new, 0) << "operator new calls in the driven hub's evaluations";
  EXPECT_EQ(allocated.c_allocator, 0) << "malloc-family calls in the driven hub's evaluations";
}

TEST_P(NoAllocationTest, SimulateAllocatesNothingPerStep) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd state = realistic_state(dynamics);
  const Eigen::VectorXd input = trim_input(dynamics);
  ConstantInput controller(input[input_index::kForce], input[input_index::kTorque]);
  NullRecorder recorder;
  const double step = resolve_timing(dynamics, RungeKutta4(dynamics), TimeOptions{}).step;
  const auto allocations_of_run = [&](int steps) {
    SimulationOptions options;
    options.time.end = steps * step;
    options.time.step = step;
    const AllocationCount before = AllocationCount::now();
    const SimulationSummary summary = simulate(dynamics, controller, state, options, recorder);
    const AllocationCount allocated = AllocationCount::now().since(before);
    EXPECT_TRUE(summary.ok()) << summary.message;
    EXPECT_EQ(summary.steps_taken, steps);
    return allocated;
  };
  allocations_of_run(10);  // warm-up (one-time initializations in the libraries)
  const AllocationCount short_run = allocations_of_run(10);
  const AllocationCount long_run = allocations_of_run(1000);
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  EXPECT_GT(short_run.c_allocator, 0);  // the set-up allocates, and the counter sees it
  EXPECT_EQ(long_run.operator_new, short_run.operator_new) << "operator new calls per step";
  EXPECT_EQ(long_run.c_allocator, short_run.c_allocator) << "malloc-family calls per step";
}

INSTANTIATE_TEST_SUITE_P(
    BothDiscretizations, NoAllocationTest,
    ::testing::Values(
        Case{DiscretizationMethod::finite_difference, 21},
        Case{DiscretizationMethod::finite_difference, 81},
        Case{DiscretizationMethod::assumed_modes, 1}, Case{DiscretizationMethod::assumed_modes, 20},
        Case{DiscretizationMethod::finite_difference, 21, true},
        Case{DiscretizationMethod::finite_difference, 81, true},
        Case{DiscretizationMethod::assumed_modes, 1, true},
        Case{DiscretizationMethod::assumed_modes, 20, true},
        Case{DiscretizationMethod::finite_difference, 21, false, InflowKind::uniform},
        Case{DiscretizationMethod::finite_difference, 21, false, InflowKind::bem},
        Case{DiscretizationMethod::assumed_modes, 1, false, InflowKind::uniform},
        Case{DiscretizationMethod::assumed_modes, 1, true, InflowKind::bem},
        Case{DiscretizationMethod::finite_difference, 21, false, InflowKind::none, true},
        Case{DiscretizationMethod::finite_difference, 21, false, InflowKind::uniform, true},
        Case{DiscretizationMethod::finite_difference, 21, true, InflowKind::bem, true},
        Case{DiscretizationMethod::assumed_modes, 1, true, InflowKind::bem, true, true},
        Case{DiscretizationMethod::finite_difference, 21, true, std::nullopt, false, false, true},
        Case{DiscretizationMethod::assumed_modes, 2, true, std::nullopt, false, false, true}),
    case_name);

// --- Positive controls: the checks above would see an allocation if there were one. ------

TEST(NoAllocationControls, CountersSeeAllocationsInsideTheLibrary) {
  if (!ROTORBEAM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under ASan";
  const std::unique_ptr<HubBeamSystem> system =
      make_system({DiscretizationMethod::finite_difference, 21});
  const Eigen::VectorXd state = realistic_state(*system);

  // An Eigen temporary in library code (hub_beam_system.cpp) goes to std::malloc.
  AllocationCount before = AllocationCount::now();
  const Eigen::VectorXd momentum = system->generalized_momentum(state);
  EXPECT_GT(AllocationCount::now().since(before).c_allocator, 0);
  EXPECT_EQ(momentum.size(), system->num_beam_coordinates() + 2);

  // An object made in library code (make_discretization, discretization.cpp) goes to
  // operator new.
  before = AllocationCount::now();
  const std::unique_ptr<HubBeamSystem> another =
      make_system({DiscretizationMethod::assumed_modes, 2});
  EXPECT_GT(AllocationCount::now().since(before).operator_new, 0);
  EXPECT_EQ(another->method(), DiscretizationMethod::assumed_modes);
}

TEST(NoAllocationControlsDeathTest, EigenCheckIsLiveInThisFileEvenWithNDEBUG) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        NoEigenMalloc guard;
        Eigen::VectorXd heap_vector(64);
        heap_vector.setOnes();
        std::printf("%g\n", heap_vector.sum());
      },
      "is_malloc_allowed");
}

}  // namespace
}  // namespace rotorbeam
