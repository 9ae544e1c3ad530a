"""Figures with matplotlib: time series and beam field of a run, Campbell and stability diagrams.

    import rotorbeam, rotorbeam.plot
    result = rotorbeam.run(cfg)
    fig = rotorbeam.plot.timeseries(result)      # θ̇, h, T, v(L) against t
    fig = rotorbeam.plot.beam(result)            # v(x, t) as a colour map, and snapshots
    fig = rotorbeam.plot.campbell(rotorbeam.campbell(cfg, numpy.linspace(0, 150, 61)))
    fig.savefig("figure.png", dpi=rotorbeam.plot.DPI)

    run = rotorbeam.plot.read_run("results/finite_difference")   # the files `rotorbeam run` wrote
    rotorbeam.plot.save_run_figures(run, "results/finite_difference/figures")  # `rotorbeam plot`

Each function returns the matplotlib Figure (pass ``ax=``/``axes=`` to draw into your own).
The styling is that of the paper study's report (rotorbeam.report.paper) and of the analysis
figures from files (rotorbeam.plot.analysis), which draw with these functions too. The package
imports only NumPy and matplotlib, not the compiled module: the CLI draws its figures with
`python3 -m rotorbeam.plot` (run, campbell, stability, hover; see its __main__).
"""

from __future__ import annotations

import csv
import json
import math
import os
import textwrap
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import TwoSlopeNorm

__all__ = ["timeseries", "beam", "campbell", "stability", "draw_beam", "draw_campbell", "draw_stability",
           "limit_lines", "DPI", "FD_COLOUR", "AM_COLOUR", "SPEED_STYLES", "DEFLECTION_LIMIT", "RC_PARAMS",
           "read_run", "RunFiles", "case_title", "overview", "save_run_figures", "SETTLING_BAND"]

DPI = 140
FD_COLOUR = "#1f4e9a"
AM_COLOUR = "#d2591a"
SPEED_STYLES = ["-", "--", "-.", ":"]  # continuous / dashed / dash-dot as in the paper
DEFLECTION_LIMIT = 0.20  # the paper's bound on |v|/L for linear beam theory
SETTLING_BAND = 0.02  # ±2 % of ω_d: the band of the settling time (response_metrics)
RC_PARAMS = {"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10}
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)
HZ_PER_RAD_S = 1.0 / (2.0 * math.pi)


def method_colour(method: str) -> str:
    """The report's colour of a discretization: FD blue, assumed modes orange."""
    return AM_COLOUR if method == "assumed-modes" else FD_COLOUR


def limit_lines(ax, low: float, high: float, limit: float, label: str = "20 % of L",
                colour: str = "crimson") -> None:
    """Dotted lines at ±limit (20 % of L) on the sides the data come near (half the limit)."""
    for sign, near in ((1, high > 0.5 * limit), (-1, low < -0.5 * limit)):
        if near:
            ax.axhline(sign * limit, color=colour, linewidth=0.9, linestyle=":")
            ax.text(0.995, sign * limit, label, color=colour, fontsize=8, ha="right",
                    va="bottom" if sign > 0 else "top", transform=ax.get_yaxis_transform(),
                    bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1})


# --- a run ------------------------------------------------------------------------------------

def _parameters(result: Any) -> Dict[str, Any]:
    return (getattr(result, "summary", None) or {}).get("parameters") or {}


def timeseries(result: Any, axes: Optional[Sequence[Any]] = None, label: Optional[str] = None,
               colour: Optional[str] = None, linestyle: str = "-"):
    """θ̇, h, hub torque T and tip deflection v(L) against time, 2 × 2 (a RunResult, or any
    object with the arrays t, thetadot, h, torque, tip_deflection). Pass the ``axes`` of an
    earlier call (``fig.axes``) to draw another run on top of it."""
    params = _parameters(result)
    method = params.get("discretization", {}).get("method", "")
    colour = colour or method_colour(method)
    if axes is None:
        with plt.rc_context(RC_PARAMS):
            fig, grid = plt.subplots(2, 2, figsize=(11, 7), sharex=True, constrained_layout=True)
        axes = list(grid.ravel())
        fresh = True
    else:
        axes = list(axes)
        fig = axes[0].figure
        fresh = False
    ax_speed, ax_height, ax_torque, ax_tip = axes[:4]
    t = np.asarray(result.t)
    kwargs = {"color": colour, "linestyle": linestyle, "linewidth": 1.4, "label": label}
    ax_speed.plot(t, result.thetadot, **kwargs)
    ax_height.plot(t, result.h, **kwargs)
    ax_torque.plot(t, result.torque, **kwargs)
    ax_tip.plot(t, result.tip_deflection, **kwargs)
    status = getattr(result, "status", "ok")
    if status != "ok" and len(t):
        for ax, y in ((ax_speed, result.thetadot), (ax_height, result.h), (ax_torque, result.torque),
                      (ax_tip, result.tip_deflection)):
            ax.plot(t[-1], y[-1], marker="x", color="crimson", markersize=8)
    control = params.get("control", {})
    if fresh:
        if control.get("mode") == "sdre":
            ax_speed.axhline(control.get("omega_ref", 0.0), color="0.6", linewidth=0.8, zorder=0,
                             label=r"reference $\omega_d$")
        length = params.get("beam", {}).get("length")
        if length and len(t):
            limit_lines(ax_tip, float(np.min(result.tip_deflection)), float(np.max(result.tip_deflection)),
                        DEFLECTION_LIMIT * length)
        for ax, ylabel, title in (
                (ax_speed, r"$\dot\theta$ [rad/s]", r"angular velocity $\dot\theta$"),
                (ax_height, "height h [m]", "height of the hub"),
                (ax_torque, "hub torque T [N·m]", "applied hub torque"),
                (ax_tip, "tip deflection v(L, t) [m]", "tip deflection")):
            ax.set_ylabel(ylabel)
            ax.set_title(title)
            ax.grid(True, alpha=0.3)
        for ax in (ax_torque, ax_tip):
            ax.set_xlabel("time t [s]")
        for ax in (ax_height, ax_tip):
            ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
        alpha = params.get("beam", {}).get("alpha_deg")
        pieces = [method or "", f"α = {alpha:g}°" if alpha is not None else "", control.get("mode", ""),
                  "" if status == "ok" else f"status {status}"]
        fig.suptitle(", ".join(p for p in pieces if p))
    if label is not None:
        ax_speed.legend(fontsize=9, loc="best")
    return fig


def draw_beam(fig, ax_map, ax_snap, t: np.ndarray, x: np.ndarray, v: np.ndarray, length: float,
              title: str) -> None:
    """The beam over time: colour map of v(x, t) (red up, blue down, the 20 % of L contour) on
    ``ax_map`` and snapshots v(x) at marked times on ``ax_snap`` (paper's Figure 6)."""
    bound = float(np.max(np.abs(v))) if v.size else 1.0
    bound = bound or 1.0
    norm = TwoSlopeNorm(vmin=-bound, vcenter=0.0, vmax=bound)
    mesh = ax_map.pcolormesh(t, x, v.T, shading="gouraud", cmap="RdBu_r", norm=norm, rasterized=True)
    bar = fig.colorbar(mesh, ax=ax_map)
    bar.set_label("deflection v(x, t) [m]")
    if bound > DEFLECTION_LIMIT * length:
        contour = ax_map.contour(t, x, np.abs(v.T), levels=[DEFLECTION_LIMIT * length], colors="black",
                                 linewidths=0.8, linestyles=":")
        ax_map.clabel(contour, fmt={DEFLECTION_LIMIT * length: "|v| = 0.2 L"}, fontsize=8)
    ax_map.set_xlabel("time t [s]")
    ax_map.set_ylabel("position along the beam x [m]")
    ax_map.set_title(title)

    tip = v[:, -1]
    peak = int(np.argmax(np.abs(tip)))
    times = sorted({0, peak, *[int(round(f * (len(t) - 1))) for f in (0.02, 0.1, 0.4, 1.0)]})
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(times)))
    for index, colour in zip(times, colours):
        label = f"t = {t[index]:.3g} s" + (" (largest |v(L)|)" if index == peak else "")
        ax_snap.plot(x, v[index], color=colour, linewidth=1.6, label=label)
        ax_map.axvline(t[index], color=colour, linewidth=0.8, alpha=0.8)
    limit_lines(ax_snap, float(np.min(v)), float(np.max(v)), DEFLECTION_LIMIT * length)
    ax_snap.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
    ax_snap.set_xlabel("position along the beam x [m]")
    ax_snap.set_ylabel("deflection v(x) [m]")
    ax_snap.set_title("snapshots (marked on the map)")
    ax_snap.legend(fontsize=8, loc="best")
    ax_snap.grid(True, alpha=0.3)


def beam(result: Any, title: Optional[str] = None):
    """The beam field v(x, t) of a run (``result.t``, ``result.x``, ``result.v``): colour map
    and snapshots."""
    t, x, v = np.asarray(result.t), np.asarray(result.x), np.asarray(result.v)
    params = _parameters(result)
    length = float(params.get("beam", {}).get("length", x[-1] if len(x) else 1.0))
    if title is None:
        method = params.get("discretization", {}).get("method", "")
        alpha = params.get("beam", {}).get("alpha_deg")
        title = f"beam v(x, t), {method}" + (f", α = {alpha:g}°" if alpha is not None else "")
    with plt.rc_context(RC_PARAMS):
        fig, (ax_map, ax_snap) = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True,
                                              gridspec_kw={"width_ratios": [3, 2]})
    if len(t) < 2:
        ax_map.text(0.5, 0.5, "fewer than two rows: no map", ha="center", transform=ax_map.transAxes)
        return fig
    draw_beam(fig, ax_map, ax_snap, t, x, v, length, title)
    return fig


# --- Campbell diagram and stability -----------------------------------------------------------

def draw_campbell(ax, speeds: Sequence[float], frequencies_hz: Mapping[int, Sequence[float]],
                  crossings: Iterable[Mapping[str, Any]], divergences: Iterable[Mapping[str, Any]] = (),
                  stiffened: bool = False, method: str = "",
                  compare: Optional[tuple] = None,
                  labels: Optional[Sequence[Mapping[str, Any]]] = None) -> None:
    """Campbell diagram on ``ax``: frequency [Hz] of each mode against rotor speed [rpm] (rad/s on
    top), the per-revolution lines nP, the crossings (circles) and divergences (red).
    ``frequencies_hz`` maps mode number → frequencies at ``speeds`` [rad/s]; ``compare`` is
    (speeds, frequencies_hz) of the diagram with the stiffening the other way (dashed);
    ``labels``: campbell.json's mode_labels ({mode, label, field}): the lines are named by them
    and coloured by field (one colour family per bending field)."""
    crossings = list(crossings)
    rpm = [s * RPM_PER_RAD_S for s in speeds]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    label = "stiffened" if stiffened else "unstiffened"
    names = {m["mode"]: m for m in (labels or [])}
    field_maps = {"flap": "Blues", "lag": "Reds", "flatwise": None}
    fields = sorted({m["field"] for m in names.values()})
    line_colors = {}
    for i, k in enumerate(frequencies_hz):
        entry = names.get(k)
        cmap = field_maps.get(entry["field"]) if entry else None
        if entry and cmap is None and len(fields) > 1:
            cmap = "Greens"
        if cmap:
            rank = entry["index"]
            line_colors[k] = plt.get_cmap(cmap)(0.9 - 0.5 * min(rank - 1, 5) / 5)
        else:
            line_colors[k] = colors[i % len(colors)]
    for k, f in frequencies_hz.items():
        name = names[k]["label"] if k in names else f"mode {k}"
        ax.plot(rpm, f, "-", color=line_colors[k], lw=2, label=f"{name} ({label})")
    if compare is not None:
        other = "stiffened" if not stiffened else "unstiffened"
        cspeeds, cfreqs = compare
        for i, (k, f) in enumerate(cfreqs.items()):
            ax.plot([s * RPM_PER_RAD_S for s in cspeeds], f, "--", color=line_colors.get(k, colors[i % len(colors)]),
                    lw=1.2, label=f"{names[k]['label'] if k in names else f'mode {k}'} ({other})")
    top = max((max(v for v in f if not math.isnan(v)) for f in frequencies_hz.values()
               if any(not math.isnan(v) for v in f)), default=1.0) * 1.1
    harmonics = sorted({c["harmonic"] for c in crossings} | set(range(1, 7)))
    for n in harmonics:
        line = [n * s * HZ_PER_RAD_S for s in speeds]
        ax.plot(rpm, line, ":", color="0.45", lw=1)
        # Label each line where it leaves the plot (or at the last speed).
        x_end = min(rpm[-1], top / (n * HZ_PER_RAD_S) * RPM_PER_RAD_S) if n > 0 else rpm[-1]
        ax.annotate(f"{n}P", (x_end, n * x_end / RPM_PER_RAD_S * HZ_PER_RAD_S), fontsize=8, color="0.35",
                    xytext=(2, 2), textcoords="offset points")
    for c in crossings:
        ax.plot(c["speed_rpm"], c["frequency_hz"], "o", mfc="none", mec="k", ms=6)
    for d in divergences:
        ax.axvline(d["speed_rpm"], color="r", lw=0.8, ls="--")
        ax.annotate(f"mode {d['mode']} diverges", (d["speed_rpm"], 0.02 * top), rotation=90, fontsize=8, color="r")
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0, top)
    ax.set_xlabel("rotor speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    secondary = ax.secondary_xaxis("top", functions=(lambda r: r / RPM_PER_RAD_S, lambda s: s * RPM_PER_RAD_S))
    secondary.set_xlabel("rotor speed [rad/s]")
    ax.set_title(f"Campbell diagram ({method}; o = crossings with the nP lines)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")


def _modes_by_number(omega_rad_s: np.ndarray) -> Dict[int, List[float]]:
    omega = np.atleast_2d(np.asarray(omega_rad_s, dtype=float))
    return {k + 1: list(omega[:, k] * HZ_PER_RAD_S) for k in range(omega.shape[1])}


def campbell(diagram: Any, compare: Any = None, ax: Any = None):
    """A rotorbeam.CampbellDiagram (``rotorbeam.campbell``) as the CLI's campbell.png;
    ``compare``: the diagram with centrifugal stiffening the other way (dashed)."""
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 5.5))
    else:
        fig = ax.figure
    other = None
    if compare is not None:
        other = (list(compare.speeds), _modes_by_number(compare.omega))
    draw_campbell(ax, list(diagram.speeds), _modes_by_number(diagram.omega), diagram.crossings, diagram.divergences,
                  diagram.centrifugal_stiffening, diagram.method, other, getattr(diagram, "mode_labels", None))
    fig.tight_layout()
    return fig


def draw_stability(ax, speed: float, open_loop: Sequence[Mapping[str, Any]],
                   closed_loop: Sequence[Mapping[str, Any]] = (), method: str = "") -> None:
    """Damping ratio against natural frequency of the eigenvalues of the linearization about the
    hover trim (open loop: circles; closed loop with the SDRE gain at trim: crosses)."""
    for modes_list, marker, name in ((open_loop, "o", "open loop (torque held)"),
                                     (closed_loop, "x", "closed loop (SDRE gain at trim)")):
        modes_list = [m for m in modes_list if m["frequency_hz"] > 0]
        ax.plot([m["frequency_hz"] for m in modes_list], [m["damping_ratio"] for m in modes_list], marker, ms=7,
                mfc="none" if marker == "o" else None, label=name)
        for m in modes_list:
            if m["label"].startswith("beam mode") and int(m["label"].split()[-1]) > 3:
                continue
            ax.annotate(m["label"], (m["frequency_hz"], m["damping_ratio"]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xscale("log")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("natural frequency |λ|/2π [Hz]")
    ax.set_ylabel("damping ratio −Re λ/|λ| [-]")
    ax.set_title(f"Stability about the hover trim at {speed:g} rad/s "
                 f"({speed * RPM_PER_RAD_S:.0f} rpm), {method}", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)


def draw_hover_validation(ax_ct, ax_cp, measured: Mapping[Any, Sequence[Sequence[float]]],
                          computed: Sequence[tuple], title: str = "") -> None:
    """Measured hover performance over the computed curves (docs/validation.md): C_T on ``ax_ct``
    and C_P = C_Q on ``ax_cp`` against collective pitch [deg]. ``measured`` maps a rotor's name
    (its blade count) → rows (pitch, C_T, C_P), drawn as points; ``computed`` holds (label,
    {name: rows (pitch, C_T, C_P)}), one line style per label, one colour per rotor."""
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (name, rows) in enumerate(measured.items()):
        colour = colors[i % len(colors)]
        pitch, ct, cp = (np.asarray(column, dtype=float) for column in zip(*rows))
        ax_ct.plot(pitch, ct, "o", color=colour, mfc="none", ms=6, label=f"{name}, measured")
        ax_cp.plot(pitch, cp, "o", color=colour, mfc="none", ms=6, label=f"{name}, measured")
        for j, (label, curves) in enumerate(computed):
            if name not in curves:
                continue
            c_pitch, c_ct, c_cp = (np.asarray(column, dtype=float) for column in zip(*curves[name]))
            style = SPEED_STYLES[j % len(SPEED_STYLES)]
            ax_ct.plot(c_pitch, c_ct, style, color=colour, lw=1.3, label=f"{name}, {label}")
            ax_cp.plot(c_pitch, c_cp, style, color=colour, lw=1.3, label=f"{name}, {label}")
    for ax, name in ((ax_ct, "C_T = T/(ρA(ΩR)²) [-]"), (ax_cp, "C_P = C_Q = P/(ρA(ΩR)³) [-]")):
        ax.set_xlabel("collective pitch θ [deg]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    ax_ct.legend(fontsize=7, ncol=2)
    if title:
        ax_ct.figure.suptitle(title, fontsize=10)


__all__ += ["draw_hover_validation"]


def stability(linearization: Any, ax: Any = None):
    """A rotorbeam.Linearization (``rotorbeam.linearize``) as the CLI's stability.png."""
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 5))
    else:
        fig = ax.figure
    draw_stability(ax, linearization.speed, linearization.modes, linearization.closed_loop_modes or (),
                   linearization.method)
    fig.tight_layout()
    return fig


# --- the figures of one run from its files (`rotorbeam plot`, `rotorbeam run --plot`) ---------

class RunFiles:
    """A run read back from the directory `rotorbeam run` wrote: the columns of timeseries.csv
    as arrays (t, h, hdot, theta, thetadot, force, torque, tip_deflection, tip_velocity), beam.csv
    as ``x`` (stations [m]) and ``v`` (rows × stations [m]), summary.json as ``summary`` with
    ``status`` and ``message``. A run that was killed has no summary.json: its status is then
    "unfinished". The same attributes as the Python package's RunResult, so every function of
    this module takes either."""

    COLUMNS = ("t", "h", "hdot", "theta", "thetadot", "force", "torque", "tip_deflection", "tip_velocity")

    def __init__(self, directory: Any):
        self.directory = Path(directory)
        series = self.directory / "timeseries.csv"
        if not series.is_file():
            raise FileNotFoundError(f"{self.directory}: no timeseries.csv (not the output directory of a run)")
        with open(series, newline="") as f:
            header = next(csv.reader(f), [])
        # A prescribed hub's run has one more column, drive_torque [N·m] (docs/model.md §17).
        extra = ("drive_torque",) if header[len(self.COLUMNS):] == ["drive_torque"] else ()
        rows = _read_numeric_rows(series, len(self.COLUMNS) + len(extra))
        if not rows:
            raise ValueError(f"{series}: no rows")
        data = np.array(rows, dtype=float)
        for k, name in enumerate(self.COLUMNS + extra):
            setattr(self, name, data[:, k])
        beam_file = self.directory / "beam.csv"
        self.x = np.zeros(0)
        self.v = np.zeros((0, 0))
        if beam_file.is_file():
            with open(beam_file, newline="") as f:
                header = next(csv.reader(f), [])
            stations = [float(value) for value in header[1:]]
            beam_rows = _read_numeric_rows(beam_file, len(stations) + 1, skip_header=True)
            if beam_rows:
                beam_data = np.array(beam_rows, dtype=float)
                self.x = np.array(stations)
                self.v = beam_data[:, 1:]
                self.beam_t = beam_data[:, 0]
        summary_file = self.directory / "summary.json"
        if summary_file.is_file():
            self.summary = json.loads(summary_file.read_text())
            self.status = self.summary.get("status", "?")
            self.message = self.summary.get("message", "")
        else:
            self.summary = {}
            self.status = "unfinished"
            self.message = f"no summary.json: the run did not end cleanly (last row t = {self.t[-1]:g} s)"

    def __len__(self) -> int:
        return len(self.t)


def _read_numeric_rows(path: Path, width: int, skip_header: bool = True) -> List[List[float]]:
    """The rows of a CSV file of numbers; a last row cut short (a killed run) is left out."""
    rows = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        if skip_header:
            next(reader, None)
        for row in reader:
            if len(row) != width:
                break
            try:
                rows.append([float(value) for value in row])
            except ValueError:
                break
    return rows


def read_run(directory: Any) -> RunFiles:
    """The run in ``directory`` (timeseries.csv, beam.csv, summary.json)."""
    return RunFiles(directory)


def _method_text(params: Mapping[str, Any]) -> str:
    discretization = params.get("discretization", {})
    method = discretization.get("method", "")
    if method == "assumed-modes":
        return f"AM n = {discretization.get('modes', '?')}"
    if method == "finite-difference":
        return f"FD N = {discretization.get('nodes', '?')}"
    return method


def case_title(result: Any, width: int = 110) -> str:
    """The case's key parameters and how it ended, e.g. "FD N = 21, α = 5°, SDRE ω_d = 80 rad/s,
    5 s: ok"; a run that did not end well gets its reason on the next lines."""
    params = _parameters(result)
    pieces = [_method_text(params)]
    alpha = params.get("beam", {}).get("alpha_deg")
    if alpha is not None:
        pieces.append(f"α = {alpha:g}°")
    control = params.get("control", {})
    if control.get("mode") in MODEL_BASED_MODES:
        text = f"{MODEL_BASED_MODES[control['mode']]} ω_d = {control.get('omega_ref', 0):g} rad/s"
        if control.get("ramp_time"):
            text += f" (ramp {control['ramp_time']:g} s)"
        if control.get("torque_limit"):
            text += f", |T| ≤ {control['torque_limit']:g} N·m"
        pieces.append(text)
    elif control:
        pieces.append(f"open loop T = {control.get('torque', 0):g} N·m, F = {control.get('force', 0):g} N")
    end = params.get("time", {}).get("end")
    if end is not None:
        pieces.append(f"{end:g} s")
    status = getattr(result, "status", "ok")
    title = ", ".join(p for p in pieces if p) + f": {status}"
    message = getattr(result, "message", "")
    if status != "ok" and message:
        title += "\n" + "\n".join(textwrap.wrap(message, width))
    return title


#: The controllers that track ω_d(t) on the SDRE's machinery, with their names in titles.
MODEL_BASED_MODES = {"sdre": "SDRE", "lqr-scheduled": "scheduled LQR", "finite-horizon": "finite-horizon"}


def _reference_speed(t: np.ndarray, control: Mapping[str, Any], initial_speed: float) -> np.ndarray:
    """ω_d(t): a linear ramp from θ̇(0) over control.ramp_time, then ω_d (the SDRE's reference)."""
    omega = float(control.get("omega_ref", 0.0))
    ramp = float(control.get("ramp_time", 0.0) or 0.0)
    if ramp <= 0.0:
        return np.full_like(t, omega)
    return initial_speed + (omega - initial_speed) * np.minimum(t / ramp, 1.0)


def _mark_stop(ax, t: np.ndarray, y: np.ndarray, status: str) -> None:
    if status != "ok" and len(t):
        ax.plot(t[-1], y[-1], marker="x", color="crimson", markersize=9, zorder=5)
        ax.axvline(t[-1], color="crimson", linewidth=0.8, linestyle="--", zorder=0)


def overview(result: Any):
    """The figures a person looks at first, 3 × 2: θ̇ against its reference with the ±2 % band,
    the hub torque (with ±control.torque_limit when set), the height h and the climb rate ḣ,
    the tip deflection v(L, t) with 10 % and 20 % of L marked, and the run's figures in words.
    Titled with the case's key parameters and its status; a run that stopped early is drawn to
    where it stopped (red ×), with the reason in the title."""
    params = _parameters(result)
    control = params.get("control", {})
    colour = method_colour(params.get("discretization", {}).get("method", ""))
    status = getattr(result, "status", "ok")
    t = np.asarray(result.t)
    with plt.rc_context(RC_PARAMS):
        fig, grid = plt.subplots(3, 2, figsize=(12, 10.5), constrained_layout=True)
    ax_speed, ax_torque, ax_height, ax_climb, ax_tip, ax_text = grid.ravel()
    for ax in (ax_torque, ax_height, ax_climb, ax_tip):
        ax.sharex(ax_speed)
    line = {"color": colour, "linewidth": 1.4}

    thetadot = np.asarray(result.thetadot)
    if control.get("mode") in MODEL_BASED_MODES:
        reference = _reference_speed(t, control, float(thetadot[0]) if len(thetadot) else 0.0)
        band = SETTLING_BAND * float(control.get("omega_ref", 0.0))
        ax_speed.fill_between(t, reference - band, reference + band, color="0.85", linewidth=0,
                              label=f"ω_d ± {100 * SETTLING_BAND:g} %")
        ax_speed.plot(t, reference, color="0.35", linewidth=0.9, linestyle="--", label="reference ω_d")
    ax_speed.plot(t, thetadot, label=r"$\dot\theta$", **line)
    _mark_stop(ax_speed, t, thetadot, status)
    ax_speed.set_ylabel(r"angular velocity $\dot\theta$ [rad/s]")
    ax_speed.set_title("hub speed")
    ax_speed.legend(fontsize=8, loc="lower right")

    torque = np.asarray(result.torque)
    ax_torque.plot(t, torque, **line)
    limit = float(control.get("torque_limit", 0.0) or 0.0)
    if limit > 0.0:
        for sign in (1, -1):
            ax_torque.axhline(sign * limit, color="crimson", linewidth=0.9, linestyle=":")
        ax_torque.text(0.995, limit, f"limit {limit:g} N·m", color="crimson", fontsize=8, ha="right", va="bottom",
                       transform=ax_torque.get_yaxis_transform())
    _mark_stop(ax_torque, t, torque, status)
    ax_torque.set_ylabel("hub torque T [N·m]")
    ax_torque.set_title("applied hub torque")
    peak = float(np.max(np.abs(torque))) if len(torque) else 0.0
    if peak > 50 * max(float(np.median(np.abs(torque))), 1e-12):
        # A spin-up peak dwarfs the rest: logarithmic outside 1 % of the peak.
        ax_torque.set_yscale("symlog", linthresh=max(0.01 * peak, 1e-3))

    for ax, y, label, title in ((ax_height, result.h, "height h [m]", "hub height"),
                                (ax_climb, result.hdot, "climb rate ḣ [m/s]", "climb rate")):
        y = np.asarray(y)
        ax.plot(t, y, **line)
        ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
        _mark_stop(ax, t, y, status)
        ax.set_ylabel(label)
        ax.set_title(title)

    tip = np.asarray(result.tip_deflection)
    ax_tip.plot(t, tip, **line)
    ax_tip.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
    length = params.get("beam", {}).get("length")
    if length and len(tip):
        low, high = float(np.min(tip)), float(np.max(tip))
        for fraction, shade in ((0.1, "darkorange"), (DEFLECTION_LIMIT, "crimson")):
            # Marked on the sides the data come within half of the line, or always for 10 %.
            bound = fraction * length
            for sign in (1, -1):
                near = (high if sign > 0 else -low) > 0.5 * bound or fraction == 0.1
                if near:
                    ax_tip.axhline(sign * bound, color=shade, linewidth=0.9, linestyle=":")
                    ax_tip.text(0.995, sign * bound, f"{100 * fraction:g} % of L", color=shade, fontsize=8,
                                ha="right", va="bottom" if sign > 0 else "top",
                                transform=ax_tip.get_yaxis_transform())
    _mark_stop(ax_tip, t, tip, status)
    ax_tip.set_ylabel("tip deflection v(L, t) [m]")
    ax_tip.set_title("tip deflection")

    for ax in (ax_speed, ax_torque, ax_height, ax_climb, ax_tip):
        ax.grid(True, alpha=0.3)
    for ax in (ax_climb, ax_tip):
        ax.set_xlabel("time t [s]")
    ax_climb.tick_params(labelbottom=True)

    ax_text.axis("off")
    summary = getattr(result, "summary", None) or {}
    lines = [f"status: {status}", f"simulated to t = {t[-1]:g} s ({len(t)} rows)" if len(t) else "no rows"]
    if len(t):
        lines.append(f"final speed {thetadot[-1]:.4g} rad/s, h = {result.h[-1]:.4g} m, ḣ = {result.hdot[-1]:.4g} m/s")
        if length:
            lines.append(f"max |v(L)| = {np.max(np.abs(tip)):.4g} m = {np.max(np.abs(tip)) / length:.3g} L")
        lines.append(f"peak |T| = {np.max(np.abs(torque)):.4g} N·m")
    if summary.get("derived", {}).get("hover_angular_velocity") is not None:
        lines.append(f"hover speed {summary['derived']['hover_angular_velocity']:.4g} rad/s")
    if "wall_time" in summary:
        lines.append(f"wall time {summary['wall_time']:.3g} s, {summary.get('steps', '?')} steps")
    build = summary.get("build", {})
    if build:
        lines.append(f"rotorbeam {build.get('version', '?')} ({build.get('commit', '?')})")
    ax_text.text(0.02, 0.98, "\n".join(lines), va="top", ha="left", fontsize=10, linespacing=1.6,
                 transform=ax_text.transAxes)
    fig.suptitle(case_title(result), color="black" if status == "ok" else "crimson")
    return fig


def _save_atomically(fig, path: Path) -> Path:
    """fig as PNG at ``path``, written beside it and renamed (a reader never sees half a file)."""
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        fig.savefig(temporary, dpi=DPI, format="png")
        os.replace(temporary, path)
    finally:
        if temporary.exists():
            temporary.unlink()
    plt.close(fig)
    return path


def save_run_figures(result: Any, out: Any) -> List[Path]:
    """overview.png and beam.png of a run into the folder ``out`` (created); returns the paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [_save_atomically(overview(result), out / "overview.png")]
    if np.asarray(result.v).size:
        beam_result = result
        if hasattr(result, "beam_t") and len(result.beam_t) != len(result.t):
            beam_result = type("BeamRows", (), {"t": result.beam_t, "x": result.x, "v": result.v,
                                                 "summary": getattr(result, "summary", None)})()
        fig = beam(beam_result, title="beam deflection v(x, t)")
        status = getattr(result, "status", "ok")
        fig.suptitle(case_title(result, width=150), color="black" if status == "ok" else "crimson")
        paths.append(_save_atomically(fig, out / "beam.png"))
    return paths
