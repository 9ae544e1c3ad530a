"""The figure of `rotorbeam compare-controllers` (`python3 -m rotorbeam.plot compare DIR`):
DIR/<mode>/timeseries.csv and summary.json of each compared controller -> DIR/comparison.png,
2 × 2: the spin rate against ω_d(t), the hub torque, the climb rate against ḣ_d(t) (with the
hub force when it is an input), the tip deflection. NumPy and matplotlib only.
"""
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from . import MODEL_BASED_MODES, RC_PARAMS, _method_text, _reference_speed, _save_atomically, read_run

#: The compared modes in the order of the table, with their line styles.
MODES = (("sdre", "tab:blue", "-"), ("lqr-scheduled", "tab:orange", "--"),
         ("finite-horizon", "tab:green", "-."))


def _climb_reference(t, control):
    """ḣ_d(t): control.climb_rate_ref on [climb_start, climb_end), 0 elsewhere."""
    value = float(control.get("climb_rate_ref", 0.0) or 0.0)
    start = float(control.get("climb_start", 0.0) or 0.0)
    end = float(control.get("climb_end", 0.0) or 0.0)
    on = t >= start
    if end > 0.0:
        on &= t < end
    return np.where(on, value, 0.0)


def compare(directory):
    directory = Path(directory)
    runs = [(mode, colour, style, read_run(directory / mode)) for mode, colour, style in MODES
            if (directory / mode / "timeseries.csv").exists()]
    if not runs:
        raise SystemExit(f"{directory}: no <mode>/timeseries.csv of a comparison")
    with plt.rc_context(RC_PARAMS):
        fig, grid = plt.subplots(2, 2, figsize=(12, 8), sharex=True, constrained_layout=True)
    ax_speed, ax_torque, ax_climb, ax_tip = grid.ravel()
    first = runs[0][3]
    control = first.summary.get("parameters", {}).get("control", {})
    t0 = np.asarray(first.t)
    if len(t0):
        ax_speed.plot(t0, _reference_speed(t0, control, float(first.thetadot[0])), color="0.3",
                      linewidth=0.9, linestyle=":", label="reference ω_d")
        ax_climb.plot(t0, _climb_reference(t0, control), color="0.3", linewidth=0.9, linestyle=":",
                      label=r"reference $\dot h_d$" if control.get("inputs") == "force+torque" else "hover")
    force_input = control.get("inputs") == "force+torque"
    ax_force = ax_torque.twinx() if force_input else None
    for mode, colour, style, run in runs:
        t = np.asarray(run.t)
        line = {"color": colour, "linestyle": style, "linewidth": 1.3}
        label = MODEL_BASED_MODES.get(mode, mode) + ("" if run.status == "ok" else f" ({run.status})")
        ax_speed.plot(t, run.thetadot, label=label, **line)
        ax_torque.plot(t, run.torque, label=label, **line)
        if ax_force is not None:
            ax_force.plot(t, run.force, alpha=0.5, **{**line, "linewidth": 0.9})
        ax_climb.plot(t, run.hdot, label=label, **line)
        ax_tip.plot(t, run.tip_deflection, label=label, **line)
    ax_speed.set_ylabel(r"spin rate $\dot\theta$ [rad/s]")
    ax_speed.set_title("hub speed")
    ax_torque.set_ylabel("hub torque T [N·m]")
    ax_torque.set_title("hub torque" + (" (thin, right axis: hub force F [N])" if force_input else ""))
    if ax_force is not None:
        ax_force.set_ylabel("hub force F [N]")
    torque = np.concatenate([np.abs(np.asarray(r.torque)) for *_, r in runs])
    if len(torque) and np.max(torque) > 50 * max(float(np.median(torque)), 1e-12):
        ax_torque.set_yscale("symlog", linthresh=max(0.01 * float(np.max(torque)), 1e-3))
    ax_climb.set_ylabel(r"climb rate $\dot h$ [m/s]")
    ax_climb.set_title("climb rate" + ("" if force_input else " (not controlled: torque alone)"))
    ax_tip.set_ylabel("tip deflection v(L, t) [m]")
    ax_tip.set_title("tip deflection")
    for ax in (ax_speed, ax_torque, ax_climb, ax_tip):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    for ax in (ax_climb, ax_tip):
        ax.set_xlabel("time t [s]")
    params = first.summary.get("parameters", {})
    fig.suptitle(f"controller comparison: {_method_text(params)}, "
                 f"α = {params.get('beam', {}).get('alpha_deg', 0):g}°, "
                 f"ω_d = {control.get('omega_ref', 0):g} rad/s, inputs {control.get('inputs', '?')}")
    return _save_atomically(fig, directory / "comparison.png")
