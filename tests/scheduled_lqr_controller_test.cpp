// docs/model.md §10, (D95)–(D96): the gain-scheduled LQR of control.mode = "lqr-scheduled".

#include "rotorbeam/control/scheduled_lqr_controller.hpp"

#include <gtest/gtest.h>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"

namespace rotorbeam {
namespace {

// The paper's model on one or two assumed modes (small, well-conditioned Riccati equations:
// the gains are reproducible to near machine precision there, unlike FD N = 21's).
RunConfig config_with(const std::vector<std::string>& settings) {
  std::vector<std::string> all = {
      "control.mode=lqr-scheduled",    "control.schedule_speeds=[20, 50, 80, 110]",
      "control.omega_ref=80",          "beam.centrifugal_stiffening=false",
      "aerodynamics.model=flat-plate", "discretization.method=assumed-modes",
      "discretization.modes=2"};
  all.insert(all.end(), settings.begin(), settings.end());
  return parse_run_config("", "test", all);
}

// The hover trim state of `model` at `speed` [rad/s], θ = θ(0), h = h(0): where the SDRE's z
// vanishes when ω_d = speed.
Eigen::VectorXd trim_state(const Dynamics& model, const RunConfig& config, double speed,
                           bool force_and_torque) {
  Eigen::VectorXd x = initial_state(model, config.initial);
  TrimState trim;
  model.trim(speed, 0.0, force_and_torque, trim, *model.make_workspace());
  x[state_index::kClimbRate] = 0.0;
  x[state_index::kAngularVelocity] = speed;
  for (int k = 0; k < model.num_beam_coordinates(); ++k) {
    x[state_index::beam_coordinate(k)] = trim.beam_coordinates[k];
    x[state_index::beam_velocity(k)] = 0.0;
  }
  return x;
}

// At each grid speed the scheduled gain is the SDRE's at that trim: an SDRE with ω_d = Ω_k
// (a step, so ω_d(0) = Ω_k) at the trim state has z = 0, its secant A is the Jacobian there, and
// its first (direct) Riccati solve gives K. Both inputs: T alone and [F, T].
TEST(ScheduledLqr, GainAtAGridSpeedIsTheSdreGainAtThatTrim) {
  for (const char* inputs : {"torque", "force+torque"}) {
    const RunConfig config = config_with({std::string("control.inputs=\"") + inputs + "\""});
    const auto plant = make_discretization(config.parameters, config.discretization);
    const auto controller = make_controller(config, *plant, {});
    const auto& lqr = dynamic_cast<const ScheduledLqrController&>(*controller);
    const bool both = config.control.inputs == ControlInputs::force_and_torque;
    for (const double speed : config.control.schedule_speeds) {
      ControlOptions options = config.control;
      options.mode = ControlMode::sdre;
      options.omega_ref = speed;
      const Eigen::VectorXd x = trim_state(*plant, config, speed, both);
      SdreController sdre(options, *plant, nullptr, initial_state(*plant, config.initial));
      Eigen::VectorXd u(input_index::kCount);
      sdre.update(0.0, x, u);
      const Eigen::MatrixXd& expected = sdre.last_riccati().K;
      const Eigen::MatrixXd gain = lqr.gain_at(speed);
      ASSERT_EQ(gain.rows(), both ? 2 : 1);
      // The Riccati solver's accuracy: its relative residual is at most 1e-10.
      EXPECT_LE((gain - expected).norm(), 1e-8 * expected.norm())
          << inputs << " at " << speed << " rad/s";
      // z = 0 at the trim: u is the feed-forward alone.
      EXPECT_NEAR(u[input_index::kTorque], sdre.design(0.0, x).feedforward[both ? 1 : 0], 1e-9);
    }
  }
}

// (D96): linear in Ω per entry between two grid speeds, the nearest end outside the grid.
TEST(ScheduledLqr, InterpolatesLinearlyAndClampsOutsideTheGrid) {
  const RunConfig config = config_with({});
  const auto plant = make_discretization(config.parameters, config.discretization);
  const auto controller = make_controller(config, *plant, {});
  const auto& lqr = dynamic_cast<const ScheduledLqrController&>(*controller);
  const std::vector<Eigen::MatrixXd>& K = lqr.gains();
  ASSERT_EQ(K.size(), 4u);
  // 60 rad/s is a third of the way from 50 to 80.
  EXPECT_LE((lqr.gain_at(60.0) - (2.0 * K[1] + K[2]) / 3.0).norm(), 1e-13 * K[2].norm());
  EXPECT_EQ(lqr.gain_at(0.0), K.front());
  EXPECT_EQ(lqr.gain_at(500.0), K.back());
  // The gains differ across the grid (else the interpolation would check nothing).
  EXPECT_GT((K[0] - K[3]).norm(), 1e-3 * K[3].norm());
}

// A spin-up from rest with a step reference: the measured speed starts below the grid and is
// clamped (counted); no Riccati solve in the loop; the speed reaches ω_d.
TEST(ScheduledLqr, SpinsUpWithoutARiccatiSolveInTheLoop) {
  RunConfig config = config_with({"time.end=3"});
  const auto plant = make_discretization(config.parameters, config.discretization);
  const auto controller = make_controller(config, *plant, {});
  struct Last final : Recorder {
    double speed = 0.0;
    void record(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>&) override {
      speed = x[state_index::kAngularVelocity];
    }
  } last;
  SimulationOptions options;
  options.time = config.time;
  const SimulationSummary summary =
      simulate(*plant, *controller, initial_state(*plant, config.initial), options, last);
  ASSERT_TRUE(summary.ok()) << summary.message;
  EXPECT_NEAR(last.speed, 80.0, 0.02 * 80.0);
  const ControllerStatistics s = controller->statistics();
  ASSERT_TRUE(s.schedule && s.sdre);
  EXPECT_EQ(s.sdre->riccati_solves, 0);
  EXPECT_GT(s.schedule->clamped_updates, 0);  // θ̇ < 20 rad/s at the start
  EXPECT_LT(s.schedule->clamped_updates, s.schedule->updates);
  EXPECT_EQ(s.schedule->updates, summary.controller_updates);
  EXPECT_DOUBLE_EQ(s.schedule->lowest_speed, 0.0);
}

void expect_input_error(const std::vector<std::string>& settings,
                        const std::vector<std::string>& words) {
  try {
    config_with(settings);
    ADD_FAILURE() << "no error for " << settings.front();
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& word : words)
      EXPECT_NE(message.find(word), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(ScheduledLqr, RefusesAGridThatDoesNotCoverTheReference) {
  // ω_d = 80 above the grid's 60; a ramp from θ̇(0) = 0 below its 20.
  expect_input_error({"control.schedule_speeds=[20, 40, 60]"},
                     {"control.schedule_speeds", "80 rad/s", "control.omega_ref"});
  expect_input_error({"control.ramp_time=1"},
                     {"control.schedule_speeds", "0 rad/s", "initial.angular_velocity"});
  expect_input_error({"control.schedule_speeds=[]"}, {"control.schedule_speeds", "needs"});
  expect_input_error({"control.schedule_speeds=[20, 80, 50]"},
                     {"control.schedule_speeds", "must increase"});
  // A step to 80 needs only 80 in the grid; a ramp from 0 covered by a grid from 0 is fine.
  EXPECT_NO_THROW(config_with({"control.schedule_speeds=[80]"}));
  EXPECT_NO_THROW(config_with({"control.ramp_time=1", "control.schedule_speeds=[0, 40, 80]"}));
}

}  // namespace
}  // namespace rotorbeam
