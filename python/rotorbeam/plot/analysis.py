"""Figures of the linear analyses, from the files the commands write (`python3 -m rotorbeam.plot`):

    campbell(DIR)     DIR/campbell.csv, campbell.json (+ campbell_compare.csv) -> DIR/campbell.png
    stability(DIR)    DIR/linearization.json -> DIR/stability.png
    hover(DIR)        DIR/hover.json -> DIR/hover.png

Hz and rpm on the axes, as rotor engineers read them; the files keep rad/s. The drawing is
rotorbeam.plot's (draw_campbell, draw_stability): NumPy and matplotlib, not the compiled module.
"""
import csv
import json
from pathlib import Path

import matplotlib.pyplot as plt

from . import draw_campbell, draw_stability


def read_campbell_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    speeds = [float(r["speed_rad_s"]) for r in rows]
    modes = sorted(int(k.split("_")[1]) for k in rows[0] if k.startswith("f_")) if rows else []
    freqs = {k: [float(r[f"f_{k}_hz"]) for r in rows] for k in modes}
    return speeds, freqs


def campbell(directory):
    directory = Path(directory)
    summary = json.loads((directory / "campbell.json").read_text())
    speeds, freqs = read_campbell_csv(directory / "campbell.csv")
    compare = directory / "campbell_compare.csv"
    fig, ax = plt.subplots(figsize=(8, 5.5))
    draw_campbell(ax, speeds, freqs, summary["crossings"], summary.get("divergences", []),
                  summary.get("centrifugal_stiffening", False), summary.get("method", ""),
                  read_campbell_csv(compare) if compare.exists() else None, summary.get("mode_labels"))
    fig.tight_layout()
    fig.savefig(directory / "campbell.png", dpi=130)
    plt.close(fig)


def stability(directory):
    directory = Path(directory)
    lin = json.loads((directory / "linearization.json").read_text())
    fig, ax = plt.subplots(figsize=(8, 5))
    draw_stability(ax, lin["speed_rad_s"], lin.get("open_loop", []), lin.get("closed_loop", []),
                   lin.get("method", ""))
    fig.tight_layout()
    fig.savefig(directory / "stability.png", dpi=130)
    plt.close(fig)


def hover(directory):
    directory = Path(directory)
    summary = json.loads((directory / "hover.json").read_text())
    points = summary["points"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    pitch = [p["pitch_deg"] for p in points]
    ax = axes[0][0]
    ax.plot(pitch, [p["CT"] for p in points], "o-", label="C_T")
    ax.set_xlabel("collective pitch α [deg]")
    ax.set_ylabel("C_T [-]")
    ax2 = ax.twinx()
    ax2.plot(pitch, [p["CP"] for p in points], "s--", color="C1", label="C_P")
    ax2.set_ylabel("C_P = C_Q [-]")
    ax.set_title("thrust and power coefficients", fontsize=10)
    ax.grid(alpha=0.3)
    ax = axes[0][1]
    ax.plot(pitch, [p["figure_of_merit"] for p in points], "o-")
    ax.set_xlabel("collective pitch α [deg]")
    ax.set_ylabel("figure of merit [-]")
    ax.grid(alpha=0.3)
    for p in points:
        x = p["span"]["x"]
        label = f"{p['pitch_deg']:g}°"
        axes[1][0].plot(x, p["span"]["induced_velocity"], label=label)
        axes[1][1].plot(x, p["span"]["lift_coefficient"], label=label)
    axes[1][0].set_xlabel("x [m] from the root")
    axes[1][0].set_ylabel("induced velocity v_i [m/s]")
    axes[1][1].set_xlabel("x [m] from the root")
    axes[1][1].set_ylabel("lift coefficient C_L [-]")
    for ax in axes[1]:
        ax.grid(alpha=0.3)
        if len(points) <= 8:
            ax.legend(fontsize=7)
    fig.suptitle(f"rotorbeam hover ({summary.get('aerodynamics', '')}, "
                 f"V_c = {summary.get('climb_speed', 0):g} m/s)", fontsize=11)
    fig.tight_layout()
    fig.savefig(directory / "hover.png", dpi=130)
    plt.close(fig)
