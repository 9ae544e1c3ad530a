// The time loop (simulation.hpp): the step count it refuses, and the row it writes when a
// run stops early, so that the output ends where the run ended.

#include "rotorbeam/simulation/simulation.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

struct Row {
  double time;
  Eigen::VectorXd state;
  Eigen::VectorXd input;
};

struct Rows final : Recorder {
  std::vector<Row> rows;
  void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u) override {
    rows.push_back({t, x, u});
  }
};

/// A constant torque until `at`, where it sets `stop` or throws (as a failing controller).
class StopAt final : public Controller {
 public:
  StopAt(double at, std::atomic<bool>* stop) : at_(at), stop_(stop) {}
  void update(double time, const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> input) override {
    if (time >= at_) {
      if (stop_ == nullptr) {
        input.setConstant(-1.0);  // a half-done update must not reach the loop
        throw RunError("no input");
      }
      stop_->store(true);
    }
    input << 0.0, 0.5 + time;
  }
  std::string name() const override { return "stop-at"; }

 private:
  double at_;
  std::atomic<bool>* stop_;
};

// The paper's model (no stiffening, the flat plate), FD N = 21.
std::unique_ptr<HubBeamSystem> beam(const Parameters& p = testing::paper_parameters()) {
  return make_discretization(
      p, testing::paper_discretization(
             {.method = DiscretizationMethod::finite_difference, .nodes = 21, .modes = 1}));
}

SimulationSummary simulate_into(Rows& rows, Controller& controller, SimulationOptions options = {},
                                const Parameters& p = testing::paper_parameters()) {
  const auto system = beam(p);
  options.time.end = 0.05;
  return simulate(*system, controller, initial_state(*system, InitialConditions{}), options, rows);
}

/// Times strictly increasing, and the last one the time the summary says the run reached.
void expect_rows_end_at_the_stop(const Rows& rows, const SimulationSummary& summary) {
  ASSERT_FALSE(rows.rows.empty());
  for (std::size_t k = 1; k < rows.rows.size(); ++k) {
    EXPECT_GT(rows.rows[k].time, rows.rows[k - 1].time) << "row " << k << " repeats or goes back";
  }
  EXPECT_DOUBLE_EQ(rows.rows.back().time, summary.end_time);
  EXPECT_EQ(rows.rows.back().state, summary.final_state);
}

// ---- Step count ----------------------------------------------------------------------------

TEST(ResolveTiming, RefusesMoreStepsThanTheMaximum) {
  const auto message = [&](const Dynamics& system, const TimeOptions& time) -> std::string {
    try {
      resolve_timing(system, *make_integrator(IntegratorKind::rk4, system), time);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  // A very stiff beam: the automatic step follows the stability bound down to ~1e-149 s,
  // which used to overflow std::lround into a single step of 1 s.
  Parameters stiff = testing::paper_parameters();
  stiff.youngs_modulus = 1e300;
  const std::string stiff_message = message(*beam(stiff), TimeOptions{});
  EXPECT_NE(stiff_message.find("time.end = 1 s needs"), std::string::npos) << stiff_message;
  EXPECT_NE(stiff_message.find("steps of the automatic step"), std::string::npos) << stiff_message;
  EXPECT_NE(stiff_message.find("1e+10"), std::string::npos) << stiff_message;
  // A huge end with the automatic step, and with a given one.
  EXPECT_NE(message(*beam(), {.end = 1e300}).find("time.end = 1e+300 s needs"), std::string::npos);
  EXPECT_NE(message(*beam(), {.end = 1e12}).find("7e+15 steps"), std::string::npos);
  EXPECT_NE(message(*beam(), {.end = 1e300, .step = 1e-4}).find("time.end / time.step"),
            std::string::npos);
  // Just below the maximum is a valid (if long) run.
  EXPECT_EQ(message(*beam(), {.end = 1e6, .step = 1e-4}), "");
  const auto system = beam();
  const auto integrator = make_integrator(IntegratorKind::rk4, *system);
  EXPECT_EQ(resolve_timing(*system, *integrator, {.end = 1e6, .step = 1e-4}).num_steps,
            10'000'000'000L);
}

TEST(ResolveTiming, OutputIntervalAtMostTheEnd) {
  EXPECT_THROW(TimeOptions({.end = 1.0, .output_interval = 2.0}).validate(), InputError);
  // The 1 ms default past a shorter end: rows at 0 and at the end only.
  const auto system = beam();
  const auto integrator = make_integrator(IntegratorKind::rk4, *system);
  const ResolvedTiming tiny = resolve_timing(*system, *integrator, {.end = 1e-300});
  EXPECT_EQ(tiny.num_steps, 1);
  EXPECT_EQ(tiny.steps_per_output, 1);
}

TEST(TimeOptions, MessagesPrintSmallValuesReadably) {
  try {
    TimeOptions({.end = -1e-7}).validate();
    FAIL() << "accepted time.end = -1e-7";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("time.end = -1e-07"), std::string::npos)
        << error.what();
  }
}

// ---- The last row of a run that stops early ------------------------------------------------

TEST(Simulate, InterruptedRunEndsWithARowAtTheStop) {
  std::atomic<bool> stop{false};
  StopAt controller(0.0105, &stop);  // between two output rows (1 ms apart)
  SimulationOptions options;
  options.stop_requested = &stop;
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller, options);
  ASSERT_EQ(summary.status, SimulationStatus::interrupted) << summary.message;
  EXPECT_GT(summary.end_time, 0.0105);
  EXPECT_LT(summary.end_time, 0.011);
  expect_rows_end_at_the_stop(rows, summary);
  EXPECT_EQ(rows.rows.size(), 12u) << "0, 1, ..., 10 ms, then the stop";
}

TEST(Simulate, StopOnAnOutputRowWritesItOnce) {
  std::atomic<bool> stop{false};
  StopAt controller(0.01 - 1e-9, &stop);  // the flag is seen on the 10 ms row
  SimulationOptions options;
  options.stop_requested = &stop;
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller, options);
  ASSERT_EQ(summary.status, SimulationStatus::interrupted) << summary.message;
  EXPECT_NEAR(summary.end_time, 0.01, 1e-12);
  expect_rows_end_at_the_stop(rows, summary);
  EXPECT_EQ(rows.rows.size(), 11u);
}

TEST(Simulate, ControllerFailureEndsWithARowAtTheFailureAndTheHeldInput) {
  StopAt controller(0.0105, nullptr);
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller);
  ASSERT_EQ(summary.status, SimulationStatus::controller_failed) << summary.message;
  expect_rows_end_at_the_stop(rows, summary);
  // The row shows the input held over the last step, not what the failed update left.
  const double held_torque = 0.5 + (summary.end_time - summary.timing.step);
  EXPECT_NEAR(rows.rows.back().input[input_index::kTorque], held_torque, 1e-12);
  EXPECT_EQ(summary.final_input, rows.rows.back().input);
}

TEST(Simulate, ControllerFailureAtTheStartWritesTheInitialRow) {
  StopAt controller(0.0, nullptr);
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller);
  ASSERT_EQ(summary.status, SimulationStatus::controller_failed) << summary.message;
  ASSERT_EQ(rows.rows.size(), 1u);
  EXPECT_EQ(rows.rows[0].time, 0.0);
  EXPECT_EQ(rows.rows[0].input, Eigen::VectorXd::Zero(input_index::kCount));
}

TEST(Simulate, DivergedRunEndsWithTheLastFiniteState) {
  // A torque far past the example's spins the rotor up within milliseconds; centrifugal
  // stiffening drives the beam's highest frequency past the RK4 bound of the fixed step.
  ConstantInput controller(0.0, 1e6);
  SimulationOptions options;
  options.deflection_limit = 1e300;
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller, options);
  ASSERT_EQ(summary.status, SimulationStatus::diverged) << summary.message;
  expect_rows_end_at_the_stop(rows, summary);
  EXPECT_TRUE(rows.rows.back().state.allFinite());
  const std::string& message = summary.message;
  EXPECT_NE(message.find("non-finite at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("beam deflection"), std::string::npos) << message;
  EXPECT_NE(message.find("time.step"), std::string::npos) << message;
}

TEST(Simulate, CompleteRunIsUnchanged) {
  ConstantInput controller(0.0, 0.5);
  Rows rows;
  const SimulationSummary summary = simulate_into(rows, controller);
  ASSERT_TRUE(summary.ok()) << summary.message;
  expect_rows_end_at_the_stop(rows, summary);
  EXPECT_EQ(rows.rows.size(), 51u);
  EXPECT_DOUBLE_EQ(summary.end_time, 0.05);
}

}  // namespace
}  // namespace rotorbeam
