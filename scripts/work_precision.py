#!/usr/bin/python3
"""Work-precision of the time integrators (docs/integrators.md, docs/performance.md).

For each case and each integrator over several tolerances (adaptive, implicit) or steps (rk4,
as fractions of its stability bound), runs `rotorbeam run` to t = 1 s and takes the relative
error of the tip deflection v(L, 1 s) and of θ̇(1 s) against the case's reference run (the
tightest: by default implicit at rtol = 1e-11, atol = 1e-14; --reference), and the simulation's
wall time from summary.json. Cases (centrifugal stiffening on in all):

    fd21, fd81, fd201, am3         open loop, examples/open_loop.toml (0.5 N·m spin-up, flat
                                   plate), FD N = 21/81/201 or assumed modes n = 3
    fd21-sdre, ..., am3-sdre       closed loop, examples/finite_difference.toml: SDRE designed on
                                   [control.model] assumed modes n = 2, sampled at 1 kHz, blade
                                   elements with BEMT inflow

Writes a CSV table and one PNG figure, and prints, for the issue's speed goals, the wall time
each integrator needs for a relative tip-deflection error of 1e-6 (interpolated in log-log
between the runs that bracket it).

    /usr/bin/python3 scripts/work_precision.py BUILD_DIR OUT_DIR [--quick]
        [--cases fd21,fd81,...] [--tolerances 1e-4,1e-6,...] [--fractions 0.9,0.45,...]
        [--reference implicit:1e-11]

--quick: fd21 and am3 open loop, three tolerances, two rk4 steps (about a minute).
"""
import argparse
import csv
import json
import math
import subprocess
import tempfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
MESHES = {
    "fd21": ["discretization.method=finite-difference", "discretization.nodes=21"],
    "fd81": ["discretization.method=finite-difference", "discretization.nodes=81"],
    "fd201": ["discretization.method=finite-difference", "discretization.nodes=201"],
    "am3": ["discretization.method=assumed-modes", "discretization.modes=3"],
}
CLOSED_LOOP = ["control.rate_hz=1000", "control.model.method=assumed-modes",
               "control.model.modes=2", "aerodynamics.model=blade-element",
               "aerodynamics.inflow=bem"]
COMMON = ["beam.centrifugal_stiffening=true", "time.end=1.0", "time.output_interval=0.1"]
TOLERANCES = [1e-4, 1e-6, 1e-8, 1e-10]
RK4_FRACTIONS = [0.9, 0.45, 0.2, 0.1]  # of the stability bound
GOAL = 1e-6  # relative tip-deflection error of the speed goals
DEFAULT_CASES = "fd21,fd81,fd201,am3,fd21-sdre,fd81-sdre,fd201-sdre,am3-sdre"


def case_settings(case):
    """The example file and the --set overrides of a case name ("fd81", "fd81-sdre")."""
    mesh, _, control = case.partition("-")
    if control == "sdre":
        return "examples/finite_difference.toml", MESHES[mesh] + CLOSED_LOOP
    return "examples/open_loop.toml", MESHES[mesh]


def run(tool, case, settings):
    example, overrides = case_settings(case)
    settings = overrides + settings
    with tempfile.TemporaryDirectory() as directory:
        out = Path(directory) / "out"
        arguments = [str(tool), "run", str(SOURCE / example), "--out", str(out)]
        for setting in COMMON + settings:
            arguments += ["--set", setting]
        completed = subprocess.run(arguments, capture_output=True, text=True)
        if completed.returncode != 0:  # e.g. rk4 past the closed loop's stability: no point
            print(f"  failed ({' '.join(settings)}): {completed.stderr.strip().splitlines()[-1]}",
                  flush=True)
            return None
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
    parser.add_argument("--cases", default=DEFAULT_CASES)
    parser.add_argument("--tolerances", default=",".join(map(str, TOLERANCES)))
    parser.add_argument("--fractions", default=",".join(map(str, RK4_FRACTIONS)),
                        help="rk4 steps as fractions of its stability bound")
    parser.add_argument("--reference", default="implicit:1e-11",
                        help="the reference run, integrator:rtol (atol = 1e-3 rtol)")
    parser.add_argument("--quick", action="store_true",
                        help="fd21 and am3 open loop, rtol 1e-4/1e-6/1e-8, rk4 at 0.9 and 0.2")
    args = parser.parse_args()
    if args.quick:
        args.cases, args.tolerances, args.fractions = "fd21,am3", "1e-4,1e-6,1e-8", "0.9,0.2"
    tolerances = [float(t) for t in args.tolerances.split(",")]
    fractions = [float(f) for f in args.fractions.split(",")]
    reference_kind, reference_rtol = args.reference.split(":")
    tool = Path(args.build) / "rotorbeam"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = []
    for case in args.cases.split(","):
        reference = run(tool, case, [f"time.integrator={reference_kind}",
                                     f"time.rtol={reference_rtol}",
                                     f"time.atol={float(reference_rtol) * 1e-3!r}"])
        print(f"{case}: reference {reference_kind} at rtol = {reference_rtol}: "
              f"v(L) = {reference['tip']!r} m, θ̇ = {reference['thetadot']!r} rad/s, "
              f"{reference['steps']} steps, {reference['wall']:.3g} s", flush=True)
        bound = reference["bound"]
        runs = [("rk4", f"step={f:g}xbound", ["time.integrator=rk4", f"time.step={f * bound!r}"])
                for f in fractions]
        for kind in ("adaptive", "implicit"):
            runs += [(kind, f"rtol={tol:g}", [f"time.integrator={kind}", f"time.rtol={tol!r}",
                                              f"time.atol={tol * 1e-3!r}"]) for tol in tolerances]
        for kind, setting, settings in runs:
            result = run(tool, case, settings)
            if result is None:
                continue
            row = {"case": case, "integrator": kind, "setting": setting,
                   "tip_error": abs(result["tip"] - reference["tip"]) / abs(reference["tip"]),
                   "thetadot_error": abs(result["thetadot"] - reference["thetadot"]) /
                   abs(reference["thetadot"]),
                   "wall": result["wall"], "steps": result["steps"], "rhs": result["rhs"],
                   "reference": f"{reference_kind} rtol={reference_rtol}"}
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
    """One column per mesh, two rows (v(L), θ̇) per control (open loop, SDRE)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    meshes = list(dict.fromkeys(case.partition("-")[0] for case in cases))
    controls = list(dict.fromkeys(case.partition("-")[2] for case in cases))
    fig, axes = plt.subplots(2 * len(controls), len(meshes), figsize=(3.8 * len(meshes),
                             3.3 * 2 * len(controls)), squeeze=False)
    for column, mesh in enumerate(meshes):
        for block, control in enumerate(controls):
            case = mesh + ("-" + control if control else "")
            for offset, quantity in enumerate(("tip_error", "thetadot_error")):
                ax = axes[2 * block + offset][column]
                if case not in cases:
                    ax.set_visible(False)
                    continue
                for kind, marker in (("rk4", "o"), ("adaptive", "s"), ("implicit", "^")):
                    rows = [r for r in table if r["case"] == case and r["integrator"] == kind]
                    ax.loglog([r["wall"] for r in rows],
                              [max(r[quantity], 1e-16) for r in rows], marker=marker, label=kind)
                name = "v(L)" if quantity == "tip_error" else "dθ/dt"
                ax.set_title(f"{case}: {name} at t = 1 s", fontsize=10)
                ax.set_xlabel("wall time [s]")
                ax.set_ylabel("relative error")
                ax.grid(True, which="both", alpha=0.3)
                ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
