#!/usr/bin/env python3
"""Measured against computed for the hover tests of docs/validation.md.

    validation_table.py MEASURED.csv LABEL=DIR [LABEL=DIR ...] [--plot=FILE.png]

Two kinds of MEASURED.csv, told apart by their header:

- quantity,collective_deg,r_over_R,value (data/validation/caradonna_tung_1981.csv): one
  collective, C_T and the sectional C_L. Each DIR holds the hover.json of a `rotorbeam hover`
  run at the test's collective; the sectional C_L of the test is the normal force per blade on
  the local dynamic pressure, f_z / (1/2 rho (Omega r)^2 c), interpolated linearly between the
  computed stations.
- blades,collective_deg,CT,CP,note (data/validation/knight_hefner_1937.csv): C_T and C_P over
  the collective range of rotors with several blade counts. DIR names one run per blade count,
  with {N} standing for it (/tmp/kh/bem{N}); each hover.json holds every measured collective.
  Two tables: C_T and C_P at the measured collective with the error of each run; and per rotor
  and run, over the points at θ ≥ 4° (where the thrust is not a small difference), the range of
  the C_T error, of the collective offset θ_measured − θ_computed(C_T,measured) (the collective
  at which the run makes the measured thrust, linear between its points) and of the C_P error
  at the measured thrust (C_P of the run interpolated at C_T,measured, which leaves the
  collective's own error out). --plot=FILE.png draws the measured points over the computed C_T(θ) and
  C_P(θ) (rotorbeam.plot.draw_hover_validation).

Prints Markdown.
"""
import csv
import json
import sys
from pathlib import Path

import numpy as np

MIN_PITCH_DEG = 4.0  # the summary's points: at θ < 4° C_T is a small difference (a 0.3° offset is +50 % at 1°)


def read_measured(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith("#"))]
    header, body = [h.strip() for h in rows[0]], rows[1:]
    return header, [dict(zip(header, [c.strip() for c in r])) for r in body if r]


def read_hover(directory):
    return json.loads((Path(directory) / "hover.json").read_text())


def interpolate(xs, ys, x):
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            t = (x - xs[i]) / (xs[i + 1] - xs[i])
            return ys[i] + t * (ys[i + 1] - ys[i])
    raise ValueError(f"r/R = {x} outside the computed stations")


def error(value, reference):
    value = 0.0 if abs(value) < 1e-12 else value  # the round-off of an untwisted blade's zero thrust
    return f"{value:.4g} ({100.0 * (value / reference - 1.0):+.1f} %)" if reference != 0 else f"{value:.4g}"


def one_collective(measured, runs):
    """The Caradonna & Tung table: C_T and the sectional C_L at one collective."""
    runs = [(label, read_hover(directory)) for label, directory in runs]
    print("| quantity | measured | " + " | ".join(label for label, _ in runs) + " |")
    print("|---|---:|" + "---:|" * len(runs))
    for row in measured:
        pitch = float(row["collective_deg"])
        cells = []
        for _, summary in runs:
            cfg = summary["configuration"]
            point = next(p for p in summary["points"] if abs(p["pitch_deg"] - pitch) < 1e-9)
            if row["quantity"] == "CT":
                value = point["CT"]
            else:
                radius = cfg["hub"]["radius"] + cfg["beam"]["length"]
                rho = cfg["environment"]["air_density"]
                chord = cfg["beam"]["chord"]
                omega = point["omega"]
                xs = [(cfg["hub"]["radius"] + x) / radius for x in point["span"]["x"]]
                cl = [f / (0.5 * rho * (omega * r * radius) ** 2 * chord)
                      for f, r in zip(point["span"]["thrust_per_length"], xs)]
                value = interpolate(xs, cl, float(row["r_over_R"]))
            error_percent = 100.0 * (value / float(row["value"]) - 1.0)
            cells.append(f"{value:.5g} ({error_percent:+.1f} %)")
        name = row["quantity"] if row["quantity"] == "CT" else f"C_L at r/R = {row['r_over_R']}"
        print(f"| {name}, {pitch:g}° | {float(row['value']):.5g} | " + " | ".join(cells) + " |")


def curves(summary):
    """(pitch [deg], C_T, C_P) of a hover run, by pitch."""
    points = sorted(summary["points"], key=lambda p: p["pitch_deg"])
    return [(p["pitch_deg"], p["CT"], p["CP"]) for p in points]


def collective_range(measured, runs, plot_path=None):
    """The Knight & Hefner tables: C_T(θ) and C_P(θ) of rotors with several blade counts."""
    blades = sorted({int(r["blades"]) for r in measured})
    computed = [(label, {n: curves(read_hover(directory.replace("{N}", str(n)))) for n in blades})
                for label, directory in runs]
    print("| N_b | θ [deg] | C_T measured | " + " | ".join(f"C_T {label}" for label, _ in computed) +
          " | C_P measured | " + " | ".join(f"C_P {label}" for label, _ in computed) + " |")
    print("|---:|---:|---:|" + "---:|" * len(computed) + "---:|" + "---:|" * len(computed))
    summary = {}
    for row in measured:
        n, pitch = int(row["blades"]), float(row["collective_deg"])
        ct, cp = float(row["CT"]), float(row["CP"])
        ct_cells, cp_cells = [], []
        for label, by_blades in computed:
            table = by_blades[n]
            point = next((p for p in table if abs(p[0] - pitch) < 1e-9), None)
            if point is None:
                raise ValueError(f"{label}: no computed point at {pitch:g}° for {n} blades")
            ct_cells.append(error(point[1], ct))
            cp_cells.append(error(point[2], cp))
            if pitch >= MIN_PITCH_DEG:
                c_pitch, c_ct, c_cp = (np.array(column) for column in zip(*table))
                offset = pitch - float(np.interp(ct, c_ct, c_pitch))
                power = float(np.interp(ct, c_ct, c_cp)) / cp - 1.0
                summary.setdefault((n, label), []).append((point[1] / ct - 1.0, offset, power))
        note = f" ({row['note']})" if row.get("note") else ""
        print(f"| {n} | {pitch:g}{note} | {ct:.4g} | " + " | ".join(ct_cells) + f" | {cp:.4g} | " +
              " | ".join(cp_cells) + " |")
    print()
    print(f"Over the points at θ ≥ {MIN_PITCH_DEG:g}° (min … max):")
    print()
    print("| N_b | run | C_T error at θ | θ_meas − θ(C_T,meas) [deg] | C_P error at C_T,meas |")
    print("|---:|---|---:|---:|---:|")
    for (n, label), values in summary.items():
        ct_error, offset, power = (np.array(column) for column in zip(*values))
        print(f"| {n} | {label} | {100 * ct_error.min():+.1f} … {100 * ct_error.max():+.1f} % | "
              f"{offset.min():+.2f} … {offset.max():+.2f} | "
              f"{100 * power.min():+.1f} … {100 * power.max():+.1f} % |")
    if plot_path:
        draw(measured, computed, blades, plot_path)


def draw(measured, computed, blades, plot_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # The package's pure-Python modules of this checkout (no compiled extension needed).
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))
    from rotorbeam import plot

    points = {f"{n} blades": [(float(r["collective_deg"]), float(r["CT"]), float(r["CP"]))
                              for r in measured if int(r["blades"]) == n] for n in blades}
    lines = [(label, {f"{n} blades": by_blades[n] for n in blades}) for label, by_blades in computed]
    fig, (ax_ct, ax_cp) = plt.subplots(1, 2, figsize=(12, 5))
    plot.draw_hover_validation(ax_ct, ax_cp, points, lines,
                               "Knight & Hefner (NACA TN-626, 1937): measured (o) and rotorbeam hover")
    fig.tight_layout()
    path = Path(plot_path)
    partial = path.with_name(path.name + ".partial.png")
    fig.savefig(partial, dpi=plot.DPI)
    partial.replace(path)  # atomically: an earlier figure is never left half written


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--plot")]
    plot_path = next((a.split("=", 1)[1] for a in argv[1:] if a.startswith("--plot=")), None)
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    header, measured = read_measured(args[0])
    runs = [tuple(item.rsplit("=", 1)) for item in args[1:]]
    if "blades" in header:
        collective_range(measured, runs, plot_path)
    else:
        one_collective(measured, runs)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
