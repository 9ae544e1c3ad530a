"""Controllers in Python: the plant stepped from Python, the library's controllers as objects."""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _rotorbeam
from ._results import RunResult
from ._run import ConfigLike, ControllerLike, _callback, _native_controller, as_config, sigint_is_pythons

__all__ = ["Simulation", "SdreController", "PdController", "STATE_NAMES"]

#: The hub entries of the state vector x = [h, ḣ, θ, θ̇, c₁, ċ₁, …, c_n, ċ_n].
STATE_NAMES = ("h", "hdot", "theta", "thetadot")


class _LibraryController:
    """A controller of the C++ library with its own copy of the plant."""

    _native: Any

    def update(self, t: float, x: Sequence[float]) -> np.ndarray:
        """The input u = [F, T] (hub force [N], torque [N·m]) at time t [s] for the plant state x."""
        return self._native.update(float(t), np.asarray(x, dtype=float))

    __call__ = update

    @property
    def rate_hz(self) -> float:
        """Updates per second (0: every integration step)."""
        period = self._native.update_period
        return 1.0 / period if period > 0 else 0.0

    @property
    def name(self) -> str:
        return self._native.name

    def statistics(self) -> Dict[str, Any]:
        """The figures of summary.json's "controller" object (Riccati solves, worst residual, …)."""
        return self._native.statistics()


class SdreController(_LibraryController):
    """The SDRE speed controller of [control] (docs/model.md §10) as an object.

    ``SdreController(cfg)`` designs on ``cfg``'s plant (or its [control.model]) with its
    weights, whatever control.mode says; ``ctl.update(t, x)`` returns u = [F, T] for the plant
    state x at time t. It keeps its warm-start state between calls (make a new one for a new
    run). Pass it as ``controller=`` to ``rotorbeam.run`` or ``Simulation.run_until``: the C++
    loop then calls it without Python in between. Its ``rate_hz`` is control.rate_hz.
    """

    def __init__(self, config: ConfigLike):
        cfg = as_config(config).copy().set("control.mode", "sdre")
        self.config = cfg
        self._native = _rotorbeam.make_controller(cfg._native)


class PdController(_LibraryController):
    """The library's PD law on the hub angle (control.mode = "pd", docs/model.md (D75)):
    T = kp (θ(0) + ω_d t − θ) + kd (ω_d − θ̇) with kp [N·m/rad], kd [N·m·s/rad], saturated at
    ±torque_limit [N·m] (0 = none), F = 0, updated at ``rate_hz`` (0 = every step); ω_d is
    ``omega_ref`` (default control.omega_ref). Negative gains raise ConfigError. The reference
    point for a controller written in Python (bench/python_bench.py)."""

    def __init__(self, config: ConfigLike, kp: float, kd: float, omega_ref: Optional[float] = None,
                 torque_limit: float = 0.0, rate_hz: float = 0.0):
        cfg = as_config(config)
        self.config = cfg
        omega = float(cfg.get("control.omega_ref") if omega_ref is None else omega_ref)
        self._native = _rotorbeam.make_pd_controller(cfg._native, float(kp), float(kd), omega, float(torque_limit),
                                                     float(rate_hz))


class Simulation:
    """The plant of a configuration, stepped from Python.

    ``sim = Simulation(cfg)`` starts at t = 0 in the initial state of [initial] with the step
    of [time] (``sim.dt``; automatic: half the RK4 bound, at most 1 ms). Then

    - ``sim.step(u)``: one integration step with u = [F, T] held (``steps=k`` for k steps;
      u None holds the last input); RunError if the state diverges or passes the deflection
      limit;
    - ``sim.run_until(t, controller=f, rate_hz=...)``: steps to time t, calling the controller
      ``u = f(t, x)`` (or ``.update(t, x)``, or a library controller) at its rate and holding u
      in between, as the CLI's time loop; returns a RunResult of the rows it recorded (at the
      output interval of [time] and at t), with status "ok", "diverged", "deflection-limit",
      "controller-failed" or "interrupted" (Ctrl-C);
    - ``sim.advance(t, u)``: a step to time t with u held (rk4: to the first step at or past
      t);
    - ``sim.state`` (a copy; assignable), ``sim.t``, ``sim.input``, ``sim.deflection(x)``,
      ``sim.history()`` (every row so far, the current instant included),
      ``sim.integrator`` and ``sim.integrator_statistics()`` (steps, rejected steps, f and
      Jacobian evaluations).

    With ``time.integrator = "adaptive"`` or ``"implicit"`` the integrator chooses its own
    steps (to time.rtol, time.atol): ``dt`` is then the output interval, ``step(u, k)`` advances
    k output intervals, ``advance(t)`` to t exactly, and ``run_until`` needs a sampled
    controller (``rate_hz`` > 0, or control.rate_hz), held between samples; the rows come from
    the integrator's dense output, and the deflection limit is located to the tolerance
    (docs/integrators.md).

    A fresh Simulation run to time.end with the configuration's controller gives the rows of
    ``rotorbeam.run(cfg)``.
    """

    def __init__(self, config: ConfigLike):
        self.config = as_config(config)
        self._native = _rotorbeam.Simulation(self.config._native)

    @property
    def t(self) -> float:
        """Simulated time [s] (step index × dt)."""
        return self._native.t

    @property
    def dt(self) -> float:
        """Integration step [s]."""
        return self._native.dt

    @property
    def output_interval(self) -> float:
        """Time between recorded rows [s]."""
        return self._native.output_interval

    @property
    def state(self) -> np.ndarray:
        """The plant state x = [h, ḣ, θ, θ̇, c₁, ċ₁, …] (a copy; assign to change it)."""
        return self._native.state

    @state.setter
    def state(self, x: Sequence[float]) -> None:
        self._native.state = np.asarray(x, dtype=float)

    @property
    def input(self) -> np.ndarray:
        """The input held now, [F, T]."""
        return self._native.input

    @property
    def num_states(self) -> int:
        return self._native.num_states

    @property
    def stations(self) -> np.ndarray:
        """The output stations of the beam field [m]."""
        return self._native.stations

    def deflection(self, x: Any = None) -> Any:
        """v [m] of the current state at the stations ``x`` [m] (default: the beam's tip)."""
        length = self.config.get("beam.length")
        stations = np.atleast_1d(np.asarray(length if x is None else x, dtype=float))
        values = self._native.deflection(stations)
        return float(values[0]) if np.ndim(length if x is None else x) == 0 else values

    def step(self, u: Optional[Sequence[float]] = None, steps: int = 1) -> None:
        """``steps`` integration steps with the input u = [F, T] (or a torque T) held."""
        self._native.step(None if u is None else np.atleast_1d(np.asarray(u, dtype=float)), int(steps))

    def advance(self, t: float, u: Optional[Sequence[float]] = None) -> None:
        """A step to time ``t`` [s] with the input u = [F, T] (or a torque T) held."""
        self._native.advance(float(t), None if u is None else np.atleast_1d(np.asarray(u, dtype=float)))

    @property
    def integrator(self) -> str:
        """time.integrator: "rk4", "adaptive" or "implicit"."""
        return self._native.integrator

    def integrator_statistics(self) -> Dict[str, int]:
        """Steps, rejected steps, f and Jacobian evaluations so far."""
        return dict(self._native.integrator_statistics())

    def run_until(self, t: float, controller: ControllerLike = None, rate_hz: Optional[float] = None) -> RunResult:
        """Steps to time ``t`` [s] under ``controller`` (None: the input held); see the class."""
        native_controller, callback, rate = None, None, 0.0
        if controller is not None:
            native_controller = _native_controller(controller)
            if native_controller is None:
                callback, rate = _callback(controller, rate_hz)
        native = self._native.run_until(float(t), native_controller, callback, rate, sigint_is_pythons())
        summary = {k: native[k] for k in ("status", "message", "controller_updates", "wall_time", "end_time")}
        return RunResult._from_native(native, summary=summary)

    def history(self) -> RunResult:
        """Every row recorded since the start, and one for the current instant (with the input
        held now: a later ``step(u)`` from here does not change it)."""
        native = self._native.history()
        native.update(status="ok", message="")
        return RunResult._from_native(native, summary={"status": "ok", "message": "", "end_time": self.t})

    def __repr__(self) -> str:
        return f"<rotorbeam.Simulation t = {self.t:g} s, dt = {self.dt:g} s, {self.num_states} states>"
