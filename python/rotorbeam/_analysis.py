"""The analyses: natural frequencies, Campbell diagram, linearization about trim, hover."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List, Optional, Sequence, Union

import numpy as np

from . import _rotorbeam
from ._run import ConfigLike, as_config, sigint_is_pythons

__all__ = ["Modes", "CampbellDiagram", "Linearization", "HoverPerformance", "modes", "campbell", "linearize", "hover"]

HZ_PER_RAD_S = 1.0 / (2.0 * math.pi)
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)


@dataclass
class Modes:
    """Beam natural frequencies: ``omega`` [rad/s] and ``frequency_hz``, lowest first.

    Without a speed (hub held fixed, not rotating) they are 1-D; with speeds, rows by speed
    (``speeds`` [rad/s]; hub held vertically, air off; NaN for a divergent mode).
    """

    method: str
    omega: np.ndarray
    speeds: Optional[np.ndarray] = None
    centrifugal_stiffening: bool = False

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.omega * HZ_PER_RAD_S


@dataclass
class CampbellDiagram:
    """Frequencies against hub speed (``rotorbeam campbell``).

    ``speeds`` [rad/s]; ``omega`` [rad/s], speeds × modes (NaN where a mode is divergent);
    ``crossings``: dicts {mode, harmonic, line, speed_rad_s, speed_rpm, frequency_rad_s,
    frequency_hz} where mode k meets the line ω = nΩ; ``divergences``: {mode, speed_rad_s,
    speed_rpm}; ``interrupted``: Ctrl-C stopped it (the speeds done are there).
    Column k of ``omega`` is one mode followed across the speeds by its shape (MAC), named
    ``labels[k]`` (its dominant bending field and rank, e.g. "flatwise 2");
    ``participation[field]``: speeds × modes, that field's share of each mode's kinetic energy;
    ``mode_labels``: {mode, label, field, index, min_tracking_mac} per mode (a low MAC: the
    speed grid is too coarse to follow that mode).
    """

    method: str
    speeds: np.ndarray
    omega: np.ndarray
    crossings: List[Dict[str, Any]]
    divergences: List[Dict[str, Any]]
    centrifugal_stiffening: bool = False
    interrupted: bool = False
    labels: List[str] = field(default_factory=list)
    participation: Dict[str, np.ndarray] = field(default_factory=dict)
    mode_labels: List[Dict[str, Any]] = field(default_factory=list)

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.omega * HZ_PER_RAD_S

    @property
    def speeds_rpm(self) -> np.ndarray:
        return self.speeds * RPM_PER_RAD_S


@dataclass
class Linearization:
    """The hover trim at ``speed`` [rad/s] (hub held by the force F*) and the Jacobians there.

    ``A`` = ∂f/∂x, ``B`` = ∂f/∂u (columns F, T) at (``state``, ``input``); ``eigenvalues``: all
    of A's (open loop, torque held at T*), by frequency, each complex one followed by its
    conjugate; ``modes``: one per real eigenvalue or conjugate pair, with frequency_hz,
    damping_ratio and a label ("heave", "spin", "beam mode k", …); ``gain``: the SDRE gain
    frozen at trim (2 × n_x, rows F, T) with ``closed_loop_eigenvalues`` / ``closed_loop_modes``
    of A − B·gain. ``trim``: torque, force, hub_acceleration, beam_coordinates.
    ``A, B, eigenvalues = rotorbeam.linearize(cfg, 80)`` unpacks the first three.
    """

    method: str
    speed: float
    A: np.ndarray
    B: np.ndarray
    eigenvalues: np.ndarray
    state: np.ndarray
    input: np.ndarray
    trim: Dict[str, Any]
    modes: List[Dict[str, Any]] = field(default_factory=list)
    gain: Optional[np.ndarray] = None
    closed_loop_eigenvalues: Optional[np.ndarray] = None
    closed_loop_modes: List[Dict[str, Any]] = field(default_factory=list)

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter((self.A, self.B, self.eigenvalues))


@dataclass
class HoverPerformance:
    """Hover/axial-climb performance with the hub held (``rotorbeam hover``), one entry per
    collective pitch.

    1-D, by pitch: ``pitch_deg``, ``omega`` (the spin rate used) and ``hover_omega`` (the one
    whose thrust carries the weight m g; NaN if none) [rad/s], ``thrust`` [N], ``torque``
    [N·m], ``power`` [W], ``CT``, ``CP`` (= C_Q), ``figure_of_merit``, ``tip_deflection`` [m],
    ``uniform_inflow`` [m/s] (0 unless the inflow is uniform), ``steady_climb_rate`` [m/s]
    (NaN if none). Along the span, at the load grid ``x`` [m] (1-D), rows by pitch:
    ``induced_velocity`` [m/s], ``inflow_angle_deg``, ``angle_of_attack_deg``,
    ``lift_coefficient``, ``thrust_per_length`` [N/m] (per blade), ``deflection`` [m].
    The numbers of hover.csv / hover.json.
    """

    method: str
    aerodynamics: str
    climb_speed: float
    pitch_deg: np.ndarray
    omega: np.ndarray
    hover_omega: np.ndarray
    steady_climb_rate: np.ndarray
    thrust: np.ndarray
    torque: np.ndarray
    power: np.ndarray
    CT: np.ndarray
    CP: np.ndarray
    figure_of_merit: np.ndarray
    tip_deflection: np.ndarray
    uniform_inflow: np.ndarray
    x: np.ndarray
    induced_velocity: np.ndarray
    inflow_angle_deg: np.ndarray
    angle_of_attack_deg: np.ndarray
    lift_coefficient: np.ndarray
    thrust_per_length: np.ndarray
    deflection: np.ndarray

    @property
    def CQ(self) -> np.ndarray:
        return self.CP

    @property
    def omega_rpm(self) -> np.ndarray:
        return self.omega * RPM_PER_RAD_S


def modes(config: ConfigLike, speed: Union[None, float, Sequence[float]] = None) -> Modes:
    """The beam's natural frequencies (``rotorbeam modes``).

    speed None: hub held fixed, not rotating. A speed Ω [rad/s] or a sequence of them: the
    spinning beam, hub held vertically, air off (``rotorbeam modes --speed``); ``omega`` then
    has one row per speed (one row also for a single number).
    """
    cfg = as_config(config)
    if speed is None:
        native = _rotorbeam.modes(cfg._native, None)
        return Modes(native["method"], np.asarray(native["omega"]), None, native["centrifugal_stiffening"])
    speeds = np.atleast_1d(np.asarray(speed, dtype=float))
    if speeds.ndim != 1:
        raise ValueError("speed: a number or a 1-D sequence of hub speeds [rad/s]")
    native = _rotorbeam.modes(cfg._native, speeds.tolist())
    return Modes(native["method"], np.asarray(native["omega"]), speeds, native["centrifugal_stiffening"])


def campbell(config: ConfigLike, speeds: Sequence[float], modes: int = 3, harmonics: int = 6) -> CampbellDiagram:
    """The Campbell diagram (``rotorbeam campbell``): frequencies of ``modes`` beam modes at
    the hub ``speeds`` [rad/s] (ascending, ≥ 0; e.g. ``numpy.linspace(0, 150, 61)``), with
    the crossings of the lines 1P … ``harmonics``P found by root finding on the model, and the
    divergence speeds. Ctrl-C stops it between speeds (``interrupted``)."""
    cfg = as_config(config)
    values = np.asarray(speeds, dtype=float).ravel().tolist()
    native = _rotorbeam.campbell(cfg._native, values, int(modes), int(harmonics), sigint_is_pythons())
    return CampbellDiagram(native["method"], np.asarray(native["speeds"]), np.asarray(native["omega"]),
                           native["crossings"], native["divergences"], native["centrifugal_stiffening"],
                           native["interrupted"], [m["label"] for m in native["mode_labels"]],
                           {name: np.asarray(share) for name, share in native["participation"].items()},
                           native["mode_labels"])


def linearize(config: ConfigLike, speed: Optional[float] = None) -> Linearization:
    """Linearizes about the hover trim at ``speed`` [rad/s] (default: control.omega_ref), as
    ``rotorbeam linearize``; the closed loop uses the [control] weights whatever control.mode
    says. RunError when no trim exists at that speed."""
    cfg = as_config(config)
    value = float(cfg.get("control.omega_ref") if speed is None else speed)
    n = _rotorbeam.linearize(cfg._native, value)
    gain = np.asarray(n["gain"])
    return Linearization(n["method"], n["speed"], np.asarray(n["A"]), np.asarray(n["B"]), np.asarray(n["eigenvalues"]),
                         np.asarray(n["state"]), np.asarray(n["input"]), n["trim"], n["open_loop"],
                         gain if gain.size else None,
                         np.asarray(n["closed_loop_eigenvalues"]) if gain.size else None, n["closed_loop"])


def hover(config: ConfigLike, pitch: Union[None, float, Sequence[float]] = None, speed: Optional[float] = None,
          climb: float = 0.0) -> HoverPerformance:
    """Hover and axial-climb performance with the hub held (``rotorbeam hover``).

    ``pitch``: collective pitch [deg], a number or a sequence (default beam.alpha_deg; the
    arrays have one entry per pitch also for a single number); ``speed``: spin rate Ω [rad/s]
    (default: each pitch's hover speed); ``climb``: climb speed V_c [m/s]. Bad input raises
    ConfigError with the CLI's message; RunError where no spin rate lifts the weight (give
    ``speed``) or the trim fails.
    """
    cfg = as_config(config)
    pitches = None
    if pitch is not None:
        values = np.atleast_1d(np.asarray(pitch, dtype=float))
        if values.ndim != 1:
            raise ValueError("pitch: a number or a 1-D sequence of collective pitches [deg]")
        pitches = values.tolist()
    n = _rotorbeam.hover(cfg._native, pitches, None if speed is None else float(speed), float(climb))
    arrays = {k: np.asarray(v) for k, v in n.items() if k not in ("method", "aerodynamics", "climb_speed")}
    return HoverPerformance(method=n["method"], aerodynamics=n["aerodynamics"], climb_speed=n["climb_speed"], **arrays)
