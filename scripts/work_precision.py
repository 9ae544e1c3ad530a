#!/usr/bin/python3
"""Work-precision of the time integrators (docs/integrators.md).

For each case (open loop, the example's spin-up torque, centrifugal stiffening on) and each
integrator over several tolerances (adaptive, implicit) or steps (rk4), runs `rotorbeam run` to
t = 1 s and takes the relative error of the tip deflection v(L, 1 s) and of θ̇(1 s) against the
tightest run of all (adaptive at rtol = 1e-12), and the simulation's wall time from
summary.json. Writes a CSV table and one PNG figure, and prints, for the issue's speed goals, the
wall time each integrator needs for a relative tip-deflection error of 1e-6 (interpolated in
log-log between the runs that bracket it).

    /usr/bin/python3 scripts/work_precision.py BUILD_DIR OUT_DIR [--cases fd21,fd81,am3,fd201]
        [--tolerances 1e-4,1e-6,...] [--fractions 0.9,0.45,...]
"""
import argparse
import csv
import json
import math
import subprocess
import tempfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
CASES = {
    "fd21": ["discretization.method=finite-difference", "discretization.nodes=21"],
    "fd81": ["discretization.method=finite-difference", "discretization.nodes=81"],
    "fd201": ["discretization.method=finite-difference", "discretization.nodes=201"],
    "am3": ["discretization.method=assumed-modes", "discretization.modes=3"],
}
COMMON = ["beam.centrifugal_stiffening=true", "time.end=1.0", "time.output_interval=0.1"]
TOLERANCES = [1e-4, 1e-6, 1e-8, 1e-10]
RK4_FRACTIONS = [0.9, 0.45, 0.2, 0.1]  # of the stability bound
GOAL = 1e-6  # relative tip-deflection error of the speed goals


def run(tool, settings):
    with tempfile.TemporaryDirectory() as directory:
        out = Path(directory) / "out"
        arguments = [str(tool), "run", str(SOURCE / "examples/open_loop.toml"), "--out", str(out)]
        for setting in COMMON + settings:
            arguments += ["--set", setting]
        subprocess.run(arguments, check=True, capture_output=True, text=True)
        summary = json.loads((out / "summary.json").read_text())
    final = summary["final_state"]
    return {"tip": final["tip_deflection"], "thetadot": final["thetadot"],
            "wall": summary["wall_time"], "steps": summary["integrator"]["steps"],
            "rhs": summary["integrator"]["rhs_evaluations"],
            "bound": summary["derived"]["max_stable_step"]}


def time_at_goal(rows):
    """Wall time at the goal error, log-log interpolated between bracketing runs (None if none)."""
    points = sorted((r["tip_error"], r["wall"]) for r in rows if r["tip_error"] > 0)
    for (e1, w1), (e2, w2) in zip(points, points[1:]):
        if e1 <= GOAL <= e2:
            s = (math.log(GOAL) - math.log(e1)) / (math.log(e2) - math.log(e1))
            return math.exp(math.log(w1) + s * (math.log(w2) - math.log(w1)))
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("out")
    parser.add_argument("--cases", default="fd21,fd81,am3")
    parser.add_argument("--tolerances", default=",".join(map(str, TOLERANCES)))
    parser.add_argument("--fractions", default=",".join(map(str, RK4_FRACTIONS)),
                        help="rk4 steps as fractions of its stability bound")
    args = parser.parse_args()
    tolerances = [float(t) for t in args.tolerances.split(",")]
    fractions = [float(f) for f in args.fractions.split(",")]
    tool = Path(args.build) / "rotorbeam"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = []
    for case in args.cases.split(","):
        reference = run(tool, CASES[case] + ["time.integrator=adaptive", "time.rtol=1e-12",
                                             "time.atol=1e-14"])
        bound = reference["bound"]
        runs = [("rk4", f"step={f:g}xbound", ["time.integrator=rk4", f"time.step={f * bound!r}"])
                for f in fractions]
        for kind in ("adaptive", "implicit"):
            runs += [(kind, f"rtol={tol:g}", [f"time.integrator={kind}", f"time.rtol={tol!r}",
                                              f"time.atol={tol * 1e-3!r}"]) for tol in tolerances]
        for kind, setting, settings in runs:
            result = run(tool, CASES[case] + settings)
            row = {"case": case, "integrator": kind, "setting": setting,
                   "tip_error": abs(result["tip"] - reference["tip"]) / abs(reference["tip"]),
                   "thetadot_error": abs(result["thetadot"] - reference["thetadot"]) /
                   abs(reference["thetadot"]),
                   "wall": result["wall"], "steps": result["steps"], "rhs": result["rhs"]}
            print(", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                            for k, v in row.items()), flush=True)
            table.append(row)
    with open(out / "work_precision.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(table[0]))
        writer.writeheader()
        writer.writerows(table)
    print(f"\nwall time [s] at a relative tip-deflection error of {GOAL:g} at t = 1 s:")
    for case in args.cases.split(","):
        times = {kind: time_at_goal([r for r in table if r["case"] == case and
                                     r["integrator"] == kind])
                 for kind in ("rk4", "adaptive", "implicit")}
        print(case, ", ".join(f"{k} {v:.3g}" if v else f"{k} -" for k, v in times.items()))
    plot(table, args.cases.split(","), out / "work_precision.png")


def plot(table, cases, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(cases), figsize=(4 * len(cases), 7), squeeze=False)
    for column, case in enumerate(cases):
        for row, quantity in enumerate(("tip_error", "thetadot_error")):
            ax = axes[row][column]
            for kind, marker in (("rk4", "o"), ("adaptive", "s"), ("implicit", "^")):
                rows = [r for r in table if r["case"] == case and r["integrator"] == kind]
                ax.loglog([r["wall"] for r in rows], [max(r[quantity], 1e-16) for r in rows],
                          marker=marker, label=kind)
            ax.set_title(f"{case}: {'v(L)' if row == 0 else 'θ̇'} at t = 1 s")
            ax.set_xlabel("wall time [s]")
            ax.set_ylabel("relative error")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
