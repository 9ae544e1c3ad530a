"""Simulation stepped with time.integrator = "adaptive" | "implicit" (docs/integrators.md,
"Python"): a step to a given time with the input held gives the CLI's run, stepping by hand
agrees with it to the tolerance, both agree with rk4 at a small step, a sampled Python
controller is held between its samples, and the deflection limit is located, not stepped over."""

import numpy as np
import pytest

import rotorbeam

END = 0.05  # [s]


@pytest.fixture(params=["adaptive", "implicit"])
def error_controlled(request, root):
    """FD N = 21, open loop with T = 0.5 N·m (examples/open_loop.toml), 50 ms, rtol 1e-8."""
    return (rotorbeam.Config.from_toml(root / "examples" / "open_loop.toml")
            .set("time.end", END).set("time.integrator", request.param)
            .set("time.rtol", 1e-8).set("time.atol", 1e-11))


def inputs(cfg):
    return [cfg.get("control.force"), cfg.get("control.torque")]


def test_a_step_to_the_end_gives_the_cli_run(error_controlled):
    run = rotorbeam.run(error_controlled, progress=False)
    sim = rotorbeam.Simulation(error_controlled)
    assert sim.integrator == error_controlled.get("time.integrator")
    assert sim.dt == pytest.approx(1e-3)  # the output interval: step()'s unit
    sim.advance(END, inputs(error_controlled))
    assert sim.t == END
    history = sim.history()
    assert np.array_equal(history.t, run.t)
    # One segment from the same state with the same held input: the same integrator steps.
    for name in ("h", "hdot", "theta", "thetadot"):
        np.testing.assert_allclose(getattr(history, name)[1:], getattr(run, name)[1:], rtol=1e-12,
                                   atol=1e-15, err_msg=name)
    assert sim.integrator_statistics()["steps"] == run.summary["integrator"]["steps"]


def test_stepping_by_hand_agrees_to_the_tolerance_and_with_rk4(error_controlled, fd_open_loop):
    whole = rotorbeam.Simulation(error_controlled)
    whole.advance(END, inputs(error_controlled))
    by_hand = rotorbeam.Simulation(error_controlled)
    for _ in range(round(END / by_hand.dt)):  # a restart at each output interval
        by_hand.step(inputs(error_controlled))
    assert by_hand.t == pytest.approx(END, abs=1e-15)
    scale = np.abs(whole.state).max()
    assert np.abs(by_hand.state - whole.state).max() < 1e-6 * scale
    # rk4 at a tenth of its automatic step (a twentieth of its stability bound).
    rk4 = fd_open_loop.copy().set("time.end", END)
    rk4.set("time.step", rotorbeam.Simulation(rk4).dt / 10)
    reference = rotorbeam.Simulation(rk4)
    reference.advance(END, inputs(error_controlled))
    assert reference.t == pytest.approx(END, rel=1e-12)
    # The hub and the tip: rk4 does not follow the highest beam modes' phase (their nodal
    # velocities differ at 1e-6), only keeps them stable (docs/integrators.md).
    assert np.abs(reference.state[:4] - whole.state[:4]).max() < 1e-7 * scale
    assert reference.deflection() == pytest.approx(whole.deflection(), rel=1e-6)
    assert whole.integrator_statistics()["steps"] < by_hand.integrator_statistics()["steps"]


def test_a_python_controller_needs_a_rate_and_is_held(error_controlled):
    sim = rotorbeam.Simulation(error_controlled)
    with pytest.raises(rotorbeam.ConfigError, match="rate_hz"):
        sim.run_until(END, controller=lambda t, x: inputs(error_controlled))
    calls = []

    def constant(t, x):
        calls.append(t)
        return inputs(error_controlled)

    sampled = rotorbeam.Simulation(error_controlled).run_until(END, controller=constant, rate_hz=200)
    assert sampled.summary["status"] == "ok"
    np.testing.assert_allclose(calls, np.arange(0.0, END - 1e-12, 1 / 200), atol=1e-12)
    held = rotorbeam.Simulation(error_controlled)
    held.advance(END, inputs(error_controlled))
    assert sampled.thetadot[-1] == pytest.approx(held.state[3], rel=1e-7)


def test_the_deflection_limit_is_located(error_controlled):
    # From a straight beam, which gravity and the air then bend.
    error_controlled = error_controlled.copy().set("initial.tip_deflection", 0.0)
    free = rotorbeam.Simulation(error_controlled)
    free.advance(END, inputs(error_controlled))
    tips = free.history()
    limit = 0.5 * np.abs(tips.tip_deflection).max()
    assert limit > 1e-4
    cfg = error_controlled.copy().set("limits.tip_deflection", float(limit))
    limited = rotorbeam.Simulation(cfg)
    limited.step(inputs(cfg), steps=0)  # holds the spin-up torque
    result = limited.run_until(END)
    assert result.summary["status"] == "deflection-limit"
    assert abs(result.tip_deflection[-1]) == pytest.approx(limit, rel=1e-6)
    with pytest.raises(rotorbeam.RunError, match="limit"):
        rotorbeam.Simulation(cfg).advance(END, inputs(cfg))
