"""Controllers in Python: Simulation stepping, Python controllers against the library's."""

import numpy as np
import pytest

import rotorbeam


def assert_same_rows(a, b):
    for name in rotorbeam.TIMESERIES_COLUMNS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.v, b.v)


def test_a_python_controller_that_does_nothing_equals_the_open_loop_run(fd_open_loop):
    force, torque = fd_open_loop.get("control.force"), fd_open_loop.get("control.torque")
    open_loop = rotorbeam.run(fd_open_loop, progress=False)
    # The configuration's constant input, from Python.
    held = rotorbeam.run(fd_open_loop, progress=False, controller=lambda t, x: (force, torque))
    assert_same_rows(held, open_loop)
    assert held.summary["controller"]["name"] == "python"
    # Doing nothing at all (u = 0) equals the open loop with no torque.
    zero_cfg = fd_open_loop.copy().set("control.torque", 0.0)
    assert_same_rows(rotorbeam.run(zero_cfg, progress=False, controller=lambda t, x: [0.0, 0.0]),
                     rotorbeam.run(zero_cfg, progress=False))
    # The same through Simulation.run_until, and by stepping by hand.
    sim = rotorbeam.Simulation(fd_open_loop)
    assert_same_rows(sim.run_until(fd_open_loop.get("time.end"), controller=lambda t, x: (force, torque)),
                     open_loop)
    sim = rotorbeam.Simulation(fd_open_loop)
    steps = round(fd_open_loop.get("time.end") / sim.dt)
    sim.step([force, torque], steps=steps)
    assert sim.t == pytest.approx(fd_open_loop.get("time.end"))
    assert np.array_equal(sim.state[:4], [open_loop.h[-1], open_loop.hdot[-1], open_loop.theta[-1],
                                          open_loop.thetadot[-1]])
    assert_same_rows(sim.history(), open_loop)  # the rows so far and the current instant


def test_the_sdre_controller_object_equals_the_configured_run(am_sdre):
    configured = rotorbeam.run(am_sdre, progress=False)
    sdre = rotorbeam.SdreController(am_sdre)
    assert sdre.name == "sdre" and sdre.rate_hz == am_sdre.get("control.rate_hz")
    as_object = rotorbeam.run(am_sdre, progress=False, controller=sdre)
    assert_same_rows(as_object, configured)
    assert sdre.statistics()["riccati_solves"] > 0
    # Through Simulation, and one update called from Python.
    stepped = rotorbeam.Simulation(am_sdre).run_until(am_sdre.get("time.end"),
                                                      controller=rotorbeam.SdreController(am_sdre))
    assert_same_rows(stepped, configured)
    u = rotorbeam.SdreController(am_sdre).update(0.0, rotorbeam.Simulation(am_sdre).state)
    assert u.shape == (2,) and u[1] == configured.torque[0]


def test_the_sdre_called_from_python_each_step_equals_the_c_loop(am_sdre):
    cfg = am_sdre.copy().set("time.end", 0.05)
    configured = rotorbeam.run(cfg, progress=False)
    sdre = rotorbeam.SdreController(cfg)
    python_loop = rotorbeam.run(cfg, progress=False, controller=lambda t, x: sdre.update(t, x))
    assert_same_rows(python_loop, configured)


def test_python_pd_equals_the_c_pd(am_sdre):
    cfg = am_sdre.copy().set("control.mode", "open-loop")
    kp, kd, omega = 2000.0, 40.0, 80.0
    theta0 = np.deg2rad(cfg.get("initial.angle_deg"))

    def pd(t, x):
        return 0.0, kp * (theta0 + omega * t - x[2]) + kd * (omega - x[3])

    in_python = rotorbeam.run(cfg, progress=False, controller=pd, rate_hz=1000)
    in_cpp = rotorbeam.run(cfg, progress=False, controller=rotorbeam.PdController(cfg, kp, kd, omega, rate_hz=1000))
    assert np.allclose(in_python.thetadot, in_cpp.thetadot, rtol=1e-9, atol=0)
    assert in_python.summary["controller"]["updates"] == in_cpp.summary["controller"]["updates"] == 300


def test_the_pd_object_is_the_configured_pd_mode(am_sdre):
    cfg = am_sdre.copy().update({"control.mode": "pd", "control.pd_kp": 2000.0, "control.pd_kd": 40.0,
                                 "control.rate_hz": 1000.0})
    configured = rotorbeam.run(cfg, progress=False)
    assert configured.summary["controller"]["name"] == "pd"
    as_object = rotorbeam.run(cfg.copy().set("control.mode", "open-loop"), progress=False,
                              controller=rotorbeam.PdController(cfg, 2000.0, 40.0, rate_hz=1000))
    assert_same_rows(as_object, configured)
    with pytest.raises(rotorbeam.ConfigError, match="control.pd_kp = -1"):
        rotorbeam.PdController(cfg, -1.0, 40.0)


def test_controller_objects_rates_and_scalar_torques(fd_open_loop):
    class Constant:
        rate_hz = 100.0
        calls = 0

        def update(self, t, x):
            self.calls += 1
            return 0.5  # a torque alone

    controller = Constant()
    result = rotorbeam.run(fd_open_loop, progress=False, controller=controller)
    assert controller.calls == result.summary["controller"]["updates"] == 20
    assert np.all(result.torque == 0.5) and np.all(result.force == 0.0)


def test_exceptions_in_a_python_controller_propagate(fd_open_loop):
    def broken(t, x):
        if t > 0.05:
            raise ZeroDivisionError("controller bug")
        return 0.0, 0.0

    with pytest.raises(ZeroDivisionError, match="controller bug"):
        rotorbeam.run(fd_open_loop, progress=False, controller=broken)
    with pytest.raises(TypeError, match="a controller returns"):
        rotorbeam.run(fd_open_loop, progress=False, controller=lambda t, x: "full power")
    with pytest.raises(ZeroDivisionError):
        rotorbeam.Simulation(fd_open_loop).run_until(0.1, controller=broken)


def test_simulation_state_and_steps(fd_open_loop):
    sim = rotorbeam.Simulation(fd_open_loop)
    x = sim.state
    x[0] = 123.0  # a copy
    assert sim.state[0] == 0.0
    sim.state = x
    assert sim.state[0] == 123.0
    assert sim.t == 0.0 and sim.num_states == len(x)
    sim.step([0.0, 1.0])
    assert sim.t == pytest.approx(sim.dt) and np.array_equal(sim.input, [0.0, 1.0])
    assert sim.deflection() == pytest.approx(sim.deflection([fd_open_loop.get("beam.length")])[0])
    part = sim.run_until(0.1)
    assert part.ok and part.t[-1] == pytest.approx(0.1)
    with pytest.raises(rotorbeam.ConfigError, match="state"):
        sim.state = [1.0, 2.0]
    with pytest.raises(rotorbeam.ConfigError, match="u:"):
        sim.step([1.0, 2.0, 3.0])


def test_simulation_reports_divergence(fd_open_loop):
    sim = rotorbeam.Simulation(fd_open_loop.copy().set("time.end", 1.0))
    result = sim.run_until(1.0, controller=lambda t, x: (0.0, 1e6))
    assert result.status in ("diverged", "deflection-limit") and result.message
    with pytest.raises(rotorbeam.RunError):
        sim.step([0.0, 1e6], steps=10000)


def test_a_controller_for_another_plant_is_refused(am_sdre):
    other = rotorbeam.SdreController(am_sdre.copy().set("discretization.modes", 2))
    with pytest.raises(rotorbeam.ConfigError, match="another plant"):
        rotorbeam.run(am_sdre, progress=False, controller=other)
