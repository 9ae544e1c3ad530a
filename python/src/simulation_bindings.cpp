// Stepping the plant from Python (rotorbeam.Simulation) and the library's controllers as
// objects (rotorbeam.SdreController, rotorbeam.PdController: control/pd_controller.hpp).
//
// Simulation::run_until is the loop of simulation/simulation.cpp (simulate) from the current
// step on: the controller sampled at its rate and held in between, a row at every multiple of
// the output interval and at the end, the same stops (non-finite state, deflection limit,
// controller failure, interrupt). A fresh Simulation run to time.end
// with the configuration's controller gives the rows of rotorbeam.run.
//
// With time.integrator = "adaptive" | "implicit" the plant is stepped by a HeldInputStepper
// (a step to a given time, the integrator choosing its own steps): step() advances by whole
// output intervals, advance() to any time, run_until() samples the controller at its rate
// (required > 0) and holds it, as the CLI's error-controlled loop; rows from the dense output.
#include <chrono>
#include <cmath>

#include "bindings.hpp"
#include "controllers.hpp"
#include "rotorbeam/control/controller_factory.hpp"
#include "rotorbeam/control/pd_controller.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/controller_json.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/held_input_stepper.hpp"
#include "rotorbeam/simulation/rk4.hpp"

namespace rotorbeam::python {

namespace {

std::string seconds_text(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", t);
  return text;
}

class Simulation {
 public:
  explicit Simulation(const RunConfig& config)
      : config_(config),
        plant_(make_discretization(config.parameters, config.discretization)),
        state_(initial_state(*plant_, config.initial)),
        input_(Eigen::VectorXd::Zero(input_index::kCount)),
        deflection_limit_(config.deflection_limit > 0.0 ? config.deflection_limit
                                                        : config.parameters.length),
        recorder_(*plant_) {
    if (config.hub.motion == HubMotion::prescribed) {
      throw InputError(
          "hub.motion = \"prescribed\": the step-by-step Simulation turns a free hub; run a "
          "driven hub with rotorbeam.run");
    }
    if (config.time.error_controlled()) {
      timing_ = resolve_timing(*plant_, config.time);
      stepper_ = std::make_unique<HeldInputStepper>(*plant_, config.time, deflection_limit_);
    } else {
      integrator_ = make_integrator(config.time.integrator, *plant_);
      timing_ = resolve_timing(*plant_, *integrator_, config.time);
    }
  }

  double time() const { return stepper_ ? time_ : static_cast<double>(step_index_) * timing_.step; }
  /// rk4's step; with an error-controlled integrator the output interval, step()'s unit.
  double step_size() const { return stepper_ ? timing_.output_interval : timing_.step; }
  const char* integrator_name() const { return to_string(config_.time.integrator); }
  py::dict integrator_statistics() const {
    const IntegratorStatistics s = stepper_
                                       ? stepper_->statistics()
                                       : IntegratorStatistics{step_index_, 0, 4 * step_index_, 0};
    py::dict out;
    out["steps"] = s.steps;
    out["rejected_steps"] = s.rejected_steps;
    out["rhs_evaluations"] = s.rhs_evaluations;
    out["jacobian_evaluations"] = s.jacobian_evaluations;
    return out;
  }
  double output_interval() const { return timing_.output_interval; }
  long step_index() const { return step_index_; }
  const Eigen::VectorXd& state() const { return state_; }
  void set_state(const Eigen::VectorXd& state) {
    if (state.size() != state_.size()) {
      throw InputError("state: expected " + std::to_string(state_.size()) + " values, got " +
                       std::to_string(state.size()));
    }
    state_ = state;
  }
  const Eigen::VectorXd& input() const { return input_; }
  const HubBeamSystem& plant() const { return *plant_; }
  const RunConfig& config() const { return config_; }
  MemoryRecorder& recorder() { return recorder_; }

  /// `steps` steps with u held (None: the input held now); RunError at a failure.
  void step(const std::optional<Eigen::VectorXd>& input, long steps) {
    if (input) input_ = checked_input(*input);
    if (stepper_) {
      const double interval = timing_.output_interval;
      advance_to((std::round(time_ / interval) + static_cast<double>(steps)) * interval);
      return;
    }
    for (long k = 0; k < steps; ++k) {
      record_if_due();
      SimulationStatus status = SimulationStatus::ok;
      std::string message;
      if (!advance(status, message)) throw RunError(message);
    }
  }

  /// A step to time `end` [s] with u held (None: the input held now): rk4 to the first step at
  /// or past it; an error-controlled integrator to `end` exactly. RunError at a failure.
  void step_to(double end, const std::optional<Eigen::VectorXd>& input) {
    if (!std::isfinite(end)) throw InputError("advance: the end time must be finite [s]");
    if (input) input_ = checked_input(*input);
    if (stepper_) {
      advance_to(end);
      return;
    }
    step(std::nullopt,
         std::max(0L, static_cast<long>(std::ceil((end - time()) / timing_.step - 1e-9))));
  }

  /// Runs to `end` [s] with `controller` (nullptr: the input held). Returns the status, the
  /// message and the rows recorded by this call.
  py::dict run_until(double end, Controller* controller, PendingError& pending,
                     std::atomic<bool>& stop, bool catch_sigint) {
    if (!std::isfinite(end)) throw InputError("run_until: the end time must be finite [s]");
    if (stepper_) return run_error_controlled(end, controller, pending, stop, catch_sigint);
    const double steps_to_end = end / timing_.step;
    if (steps_to_end > TimeOptions::kMaxSteps) throw InputError("run_until: more than 1e10 steps");
    const long last_step = std::max(step_index_, static_cast<long>(std::ceil(steps_to_end - 1e-9)));
    const long first_row = recorder_.rows();
    SimulationStatus status = SimulationStatus::ok;
    std::string message;
    long updates = 0;
    const auto wall_start = std::chrono::steady_clock::now();
    {
      SigintGuard guard(&stop, catch_sigint);
      py::gil_scoped_release release;
      const double period = controller != nullptr ? controller->update_period() : 0.0;
      double next_update = time();
      Eigen::VectorXd next_input = input_;
      for (;;) {
        const double t = time();
        if (controller != nullptr && step_index_ < last_step &&
            (period == 0.0 || t >= next_update - 1e-9 * timing_.step)) {
          try {
            controller->update(t, state_, next_input);
          } catch (const RunError& error) {
            status = SimulationStatus::controller_failed;
            message = "at t = " + seconds_text(t) + ": " + error.what();
            record_now();
            break;
          }
          input_ = next_input;
          ++updates;
          next_update += period;
        }
        record_if_due();
        if (step_index_ == last_step) {
          record_now();
          break;
        }
        if (stop.load()) {
          status = SimulationStatus::interrupted;
          message = "interrupted at t = " + seconds_text(t);
          record_now();
          break;
        }
        if (!advance(status, message)) {
          record_now();
          break;
        }
      }
    }
    pending.rethrow();
    py::dict out = recorded_rows(recorder_, first_row, false);
    out["status"] = to_string(status);
    out["message"] = message;
    out["controller_updates"] = updates;
    out["wall_time"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    out["end_time"] = time();
    return out;
  }

  /// A row for the current step, unless it has one (with the input held now).
  void record_now() {
    if (stepper_) {
      if (!(last_recorded_time_ >= time_)) {
        recorder_.record(time_, state_, input_);
        last_recorded_time_ = time_;
      }
      return;
    }
    if (last_recorded_ < step_index_) {
      recorder_.record(time(), state_, input_);
      last_recorded_ = step_index_;
    }
  }

 private:
  Eigen::VectorXd checked_input(const Eigen::VectorXd& input) const {
    if (input.size() == 2) return input;
    if (input.size() == 1) return Eigen::Vector2d(0.0, input[0]);
    throw InputError("u: expected [F, T] (force [N], torque [N m]) or a torque T, got " +
                     std::to_string(input.size()) + " values");
  }
  void record_if_due() {
    if (step_index_ % timing_.steps_per_output == 0) record_now();
  }
  /// One step; false (state kept at the last finite one) with the status and message of
  /// simulate() when it fails.
  bool advance(SimulationStatus& status, std::string& message) {
    const double t = time();
    last_finite_ = state_;
    integrator_->step(time(), input_, timing_.step, state_);
    ++step_index_;
    if (!state_.allFinite()) {
      state_ = last_finite_;
      --step_index_;
      status = SimulationStatus::diverged;
      message = "the state became non-finite at t = " + seconds_text(time() + timing_.step) +
                " (the last finite state, at t = " + seconds_text(t) + ", is kept)";
      return false;
    }
    const double tip = std::abs(plant_->deflection(state_, config_.parameters.length));
    if (tip > deflection_limit_) {
      status = SimulationStatus::deflection_limit;
      message = "the tip deflection |v(L)| = " + std::to_string(tip) + " m passed the limit of " +
                std::to_string(deflection_limit_) + " m at t = " + seconds_text(time());
      return false;
    }
    return true;
  }

  /// run_until with the error-controlled integrator: samples at the controller's period.
  py::dict run_error_controlled(double end, Controller* controller, PendingError& pending,
                                std::atomic<bool>& stop, bool catch_sigint) {
    const double period = controller != nullptr ? controller->update_period() : 0.0;
    if (controller != nullptr && period == 0.0) {
      throw InputError(std::string("time.integrator = \"") + integrator_name() +
                       "\" steps a controller only at a sample rate: give rate_hz > 0 [Hz] "
                       "(or control.rate_hz for a library controller)");
    }
    const long first_row = recorder_.rows();
    SimulationStatus status = SimulationStatus::ok;
    std::string message;
    long updates = 0;
    const auto wall_start = std::chrono::steady_clock::now();
    {
      SigintGuard guard(&stop, catch_sigint);
      py::gil_scoped_release release;
      const double slack = 1e-9 * std::min(timing_.output_interval, period > 0 ? period : 1.0);
      double next_update = time_;
      Eigen::VectorXd next_input = input_;
      while (time_ < end - slack) {
        if (controller != nullptr && time_ >= next_update - slack) {
          try {
            controller->update(time_, state_, next_input);
          } catch (const RunError& error) {
            status = SimulationStatus::controller_failed;
            message = "at t = " + seconds_text(time_) + ": " + error.what();
            break;
          }
          input_ = next_input;
          ++updates;
          next_update += period;
        }
        if (stop.load()) {
          status = SimulationStatus::interrupted;
          message = "interrupted at t = " + seconds_text(time_);
          break;
        }
        if (!advance_to(controller != nullptr ? std::min(next_update, end) : end, &message)) {
          status = SimulationStatus::deflection_limit;
          break;
        }
      }
      record_now();
    }
    pending.rethrow();
    py::dict out = recorded_rows(recorder_, first_row, false);
    out["status"] = to_string(status);
    out["message"] = message;
    out["controller_updates"] = updates;
    out["wall_time"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    out["end_time"] = time_;
    return out;
  }
  /// The error-controlled step to `end` with the input held, rows from the dense output at
  /// the output interval's multiples; false (with the message) at the deflection limit; a
  /// RunError without `message`.
  bool advance_to(double end, std::string* message = nullptr) {
    record_now();
    const auto outcome = stepper_->advance(time_, state_, input_, end, timing_.output_interval,
                                           [this](double t, const Eigen::VectorXd& x) {
                                             recorder_.record(t, x, input_);
                                             last_recorded_time_ = t;
                                           });
    time_ = outcome.time;
    if (!outcome.deflection_limit) return true;
    const double tip = std::abs(plant_->deflection(state_, config_.parameters.length));
    const std::string text = "the tip deflection |v(L)| = " + std::to_string(tip) +
                             " m reached the limit of " + std::to_string(deflection_limit_) +
                             " m at t = " + seconds_text(time_);
    if (message == nullptr) throw RunError(text);
    *message = text;
    return false;
  }

  RunConfig config_;
  std::unique_ptr<HubBeamSystem> plant_;
  std::unique_ptr<HeldInputStepper> stepper_;  // adaptive, implicit; else integrator_
  double time_ = 0.0;                          // [s], with stepper_
  double last_recorded_time_ = -1.0;           // [s], with stepper_
  std::unique_ptr<Integrator> integrator_;
  ResolvedTiming timing_;
  Eigen::VectorXd state_, last_finite_, input_;
  double deflection_limit_;
  MemoryRecorder recorder_;
  long step_index_ = 0;
  long last_recorded_ = -1;
};

std::unique_ptr<BoundController> bind_controller(
    const RunConfig& config,
    const std::function<std::unique_ptr<Controller>(const Dynamics&)>& make) {
  auto bound = std::make_unique<BoundController>();
  bound->config = config;
  bound->plant = make_discretization(config.parameters, config.discretization);
  bound->controller = make(*bound->plant);
  bound->plant_key = plant_key(config);
  return bound;
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<BoundController>(
      m, "Controller", "A library controller with its own plant; see rotorbeam.SdreController")
      .def_property_readonly("name", [](const BoundController& b) { return b.controller->name(); })
      .def_property_readonly("update_period",
                             [](const BoundController& b) { return b.controller->update_period(); })
      .def(
          "update",
          [](BoundController& b, double t, const Eigen::VectorXd& x) {
            if (x.size() != b.plant->num_states()) {
              throw InputError("x: expected " + std::to_string(b.plant->num_states()) +
                               " state values, got " + std::to_string(x.size()));
            }
            Eigen::VectorXd u = Eigen::VectorXd::Zero(input_index::kCount);
            {
              py::gil_scoped_release release;
              b.controller->update(t, x, u);
            }
            return u;
          },
          py::arg("t"), py::arg("x"))
      .def("statistics", [](const BoundController& b) {
        nlohmann::json stats = to_json(b.controller->statistics());
        stats["name"] = b.controller->name();
        return to_python(stats);
      });

  m.def(
      "make_controller",
      [](const RunConfig& config) {
        return bind_controller(config, [&config](const Dynamics& plant) {
          return make_controller(config.control, config.parameters, config.discretization,
                                 config.initial, plant);
        });
      },
      py::arg("config"), "The controller of config.control (control/controller_factory.hpp)");
  m.def(
      "make_pd_controller",
      [](const RunConfig& config, double kp, double kd, double omega_ref, double torque_limit,
         double rate_hz) {
        const PdGains gains{.kp = kp,
                            .kd = kd,
                            .omega_ref = omega_ref,
                            .torque_limit = torque_limit,
                            .rate_hz = rate_hz};
        return bind_controller(config, [&](const Dynamics&) {
          return std::make_unique<PdController>(gains, config.initial.angle);
        });
      },
      py::arg("config"), py::arg("kp"), py::arg("kd"), py::arg("omega_ref"),
      py::arg("torque_limit"), py::arg("rate_hz"),
      "The PD law on the hub angle of control/pd_controller.hpp (docs/model.md (D75))");

  py::class_<Simulation>(m, "Simulation", "The plant stepped from Python; see rotorbeam.Simulation")
      .def(py::init<const RunConfig&>(), py::arg("config"))
      .def_property_readonly("t", &Simulation::time)
      .def_property_readonly("dt", &Simulation::step_size)
      .def_property_readonly("output_interval", &Simulation::output_interval)
      .def_property_readonly("step_index", &Simulation::step_index)
      .def_property(
          "state", [](const Simulation& s) { return to_numpy(s.state()); }, &Simulation::set_state)
      .def_property_readonly("input", [](const Simulation& s) { return to_numpy(s.input()); })
      .def_property_readonly("num_states",
                             [](const Simulation& s) { return s.plant().num_states(); })
      .def_property_readonly("method",
                             [](const Simulation& s) { return to_string(s.plant().method()); })
      .def_property_readonly(
          "stations",
          [](const Simulation& s) { return Eigen::VectorXd(s.plant().output_stations()); })
      .def(
          "deflection",
          [](const Simulation& s, const Eigen::VectorXd& stations) {
            Eigen::VectorXd v(stations.size());
            for (Eigen::Index i = 0; i < stations.size(); ++i)
              v[i] = s.plant().deflection(s.state(), stations[i]);
            return v;
          },
          py::arg("stations"))
      .def("step", &Simulation::step, py::arg("u"), py::arg("steps"))
      .def("advance", &Simulation::step_to, py::arg("t"), py::arg("u"))
      .def_property_readonly("integrator", &Simulation::integrator_name)
      .def("integrator_statistics", &Simulation::integrator_statistics)
      .def(
          "run_until",
          [](Simulation& s, double end, BoundController* bound, py::object callback, double rate_hz,
             bool catch_sigint) {
            std::atomic<bool> stop{false};
            PendingError pending;
            pending.stop = &stop;
            std::unique_ptr<PythonController> python_controller;
            Controller* controller = nullptr;
            if (bound != nullptr) {
              controller = &controller_for(*bound, s.config());
            } else if (!callback.is_none()) {
              python_controller = std::make_unique<PythonController>(callback, rate_hz, pending);
              controller = python_controller.get();
            }
            return s.run_until(end, controller, pending, stop, catch_sigint);
          },
          py::arg("end"), py::arg("controller"), py::arg("callback"), py::arg("rate_hz"),
          py::arg("catch_sigint"))
      .def("history", [](Simulation& s) {
        s.record_now();
        return recorded_rows(s.recorder(), 0, false);
      });
}

}  // namespace rotorbeam::python
