#!/usr/bin/env python3
"""rotorbeam's direct Riccati (CARE) solve against SciPy and Octave, on the same matrices.

For every problem file (an SDRE update exported by rotorbeam, JSON with A, B, R, Q):
  rotorbeam  `riccati_benchmark --solve FILE --repeat R` (one warm-up, R timed solves)
  SciPy      scipy.linalg.solve_continuous_are(A, B, Q, R), one warm-up, R timed with
             time.perf_counter (file loading excluded)
  Octave     [X, L, G] = care(A, B, Q, R) of the control package, one octave process for all
             problems (scripts/compare_riccati.m), one warm-up, R timed with tic/toc
Every solution is then judged here with the same formulas (relative residual in float64 and
in numpy.longdouble, symmetry, closed-loop spectral abscissa, agreement of X and of the gain
K = R⁻¹BᵀX with rotorbeam's). "median" is sorted(times)[R // 2] for all three tools, the
convention of riccati_benchmark --solve.

Writes OUT.md (the tables) and OUT.json (every figure, no matrices) and prints the tables.
It reports; it asserts nothing about time.
"""

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.linalg

SCRIPT_DIR = Path(__file__).resolve().parent
LD = np.longdouble  # x86-64: 80-bit extended precision, 64-bit mantissa


# --- Problems ------------------------------------------------------------------------------


def load_problem(path):
    """A, B, R, Q as float64 (Python's float parsing is correctly rounded: the exact doubles
    rotorbeam wrote with 17 digits)."""
    data = json.loads(Path(path).read_text())
    A, B, R, Q = (np.array(data[key], dtype=np.float64) for key in ("A", "B", "R", "Q"))
    B = B.reshape(A.shape[0], -1)
    R = R.reshape(B.shape[1], B.shape[1])
    return {"A": A, "B": B, "R": R, "Q": Q}


def case_name(path):
    """'fd21 t=0.5' from .../fd21/riccati_t=0.5.json."""
    path = Path(path)
    match = re.fullmatch(r"riccati_t=(.*)\.json", path.name)
    return f"{path.parent.name} t={match.group(1)}" if match else path.stem


def best_and_median_ms(seconds):
    ordered = sorted(seconds)
    return 1e3 * ordered[0], 1e3 * ordered[len(ordered) // 2]


# --- The three solvers ---------------------------------------------------------------------


def run_rotorbeam(benchmark, path, repeat):
    """riccati_benchmark --solve: its times are per solve_care call (CareResult::seconds)."""
    start = time.perf_counter()
    proc = subprocess.run([benchmark, "--solve", str(path), "--repeat", str(repeat)],
                          capture_output=True, text=True)
    process_wall_s = time.perf_counter() - start
    try:
        out = json.loads(proc.stdout)
    except json.JSONDecodeError:
        message = (proc.stderr.strip() or proc.stdout.strip()[:300]) or f"exit {proc.returncode}"
        return {"ok": False, "message": message}
    ok = out["status"] == "success" and out["X"] is not None
    return {
        "ok": ok,
        "message": out["message"] if ok else f"{out['status']}: {out['message']}",
        "best_ms": 1e3 * out["seconds_best"],
        "median_ms": 1e3 * out["seconds_median"],
        "method": out["method"],
        "certificate": out["certificate"],
        "reported_residual": out["relative_residual"],
        # Sanity bound: the whole process (load, repeat + 1 solves, print) per solve.
        "process_wall_per_solve_ms": 1e3 * process_wall_s / (repeat + 1),
        "X": np.array(out["X"]) if ok else None,
        "K_reported": np.array(out["K"]) if ok else None,
    }


def run_scipy(problem, repeat):
    A, B, Q, R = problem["A"], problem["B"], problem["Q"], problem["R"]
    try:
        X = scipy.linalg.solve_continuous_are(A, B, Q, R)  # warm-up, untimed
        seconds = []
        for _ in range(repeat):
            start = time.perf_counter()
            X = scipy.linalg.solve_continuous_are(A, B, Q, R)
            seconds.append(time.perf_counter() - start)
    except Exception as error:  # a failure is a result: record it
        return {"ok": False, "message": f"{type(error).__name__}: {error}"}
    best_ms, median_ms = best_and_median_ms(seconds)
    return {"ok": True, "message": "", "best_ms": best_ms, "median_ms": median_ms, "X": X}


def write_f64(path, M):
    """Raw little-endian float64, column-major: what compare_riccati.m freads."""
    np.asarray(M, dtype="<f8").ravel(order="F").tofile(path)


def run_octave(octave, problems, repeat, workdir):
    """One Octave process for every problem; returns one result per problem, in order."""
    manifest = []
    for i, problem in enumerate(problems):
        prefix = workdir / f"problem{i}"
        for key in ("A", "B", "Q", "R"):
            write_f64(f"{prefix}.{key}", problem[key])
        n, m = problem["B"].shape
        manifest.append(f"{prefix}\t{n}\t{m}")
    (workdir / "manifest.txt").write_text("\n".join(manifest) + "\n")
    results_file = workdir / "octave_results.json"
    call = (f"compare_riccati('{workdir / 'manifest.txt'}', '{results_file}', {repeat})")
    command = octave.split() + ["--no-gui", "--norc", "--quiet", "--no-window-system",
                                "--path", str(SCRIPT_DIR), "--eval", call]
    start = time.perf_counter()
    proc = subprocess.run(command, capture_output=True, text=True)
    process_wall_s = time.perf_counter() - start
    if not results_file.exists():
        message = f"octave exited {proc.returncode}: {proc.stderr.strip()[-400:]}"
        return {"process_wall_s": process_wall_s, "version": None, "control_version": None,
                "results": [{"ok": False, "message": message} for _ in problems]}
    report = json.loads(results_file.read_text())
    results = [octave_result(entry, problem)
               for entry, problem in zip(report["results"], problems)]
    return {"process_wall_s": process_wall_s, "version": report["octave_version"],
            "control_version": report["control_version"], "results": results}


def octave_result(entry, problem):
    if entry["status"] != "ok":
        return {"ok": False, "message": f"care: {entry['message']}",
                "seconds_to_error_ms": 1e3 * entry["seconds_to_error"]}
    n = problem["A"].shape[0]
    X = np.fromfile(entry["prefix"] + ".X", dtype="<f8").reshape((n, n), order="F")
    best_ms, median_ms = best_and_median_ms(np.atleast_1d(entry["seconds"]))
    return {"ok": True, "message": entry["warning"], "best_ms": best_ms,
            "median_ms": median_ms, "X": X}


# --- Judging a solution (same formulas for every tool) -------------------------------------


def fro(M):
    return np.sqrt(np.sum(M * M))


def solve_small_ld(R, rhs):
    """R⁻¹ rhs in long double by Gauss–Jordan with partial pivoting (R is m×m, m ≤ 2 here;
    numpy.linalg does not take long double)."""
    m = R.shape[0]
    aug = np.concatenate([R.astype(LD), rhs.astype(LD)], axis=1)
    for col in range(m):
        pivot = col + int(np.argmax(np.abs(aug[col:, col])))
        aug[[col, pivot]] = aug[[pivot, col]]
        aug[col] /= aug[col, col]
        for row in range(m):
            if row != col:
                aug[row] -= aug[row, col] * aug[col]
    return aug[:, m:]


def relative_residual(A, B, R, Q, X, dtype):
    """‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F), G = B R⁻¹ Bᵀ, in `dtype`."""
    A, B, Q, X = (M.astype(dtype) for M in (A, B, Q, X))
    RinvBt = solve_small_ld(R, B.T).astype(dtype) if dtype == LD else np.linalg.solve(R, B.T)
    AtX = A.T @ X
    XB = X @ B
    XGX = XB @ (RinvBt @ X)
    residual = AtX + X @ A - XGX + Q  # X A, not (AᵀX)ᵀ: X need not be symmetric
    return float(fro(residual) / (2 * fro(AtX) + fro(XGX) + fro(Q)))


def gain(problem, X):
    return np.linalg.solve(problem["R"], problem["B"].T @ X)


def judge(problem, X, X_ref, K_ref):
    """Figures of merit of X; agreement with rotorbeam's X_ref, K_ref when they exist."""
    A, B, R, Q = problem["A"], problem["B"], problem["R"], problem["Q"]
    K = gain(problem, X)
    figures = {
        "finite": bool(np.all(np.isfinite(X))),
        "residual_f64": relative_residual(A, B, R, Q, X, np.float64),
        "residual_ld": relative_residual(A, B, R, Q, X, LD),
        "asymmetry": float(fro(X - X.T) / fro(X)),
        "spectral_abscissa": float(np.max(np.linalg.eigvals(A - B @ K).real)),
    }
    figures["stabilizing"] = figures["spectral_abscissa"] < 0
    if X_ref is not None:
        figures["dX_rel"] = float(fro(X - X_ref) / fro(X_ref))
        figures["dK_rel"] = float(fro(K - K_ref) / fro(K_ref))
    return figures


# --- One problem, all tools ----------------------------------------------------------------


def compare_problem(path, problem, rotorbeam, scipy_result, octave_result_):
    case = {"case": case_name(path), "file": str(path), "n": problem["A"].shape[0],
            "m": problem["B"].shape[1]}
    X_ref = rotorbeam["X"] if rotorbeam["ok"] else None
    K_ref = gain(problem, X_ref) if X_ref is not None else None
    if X_ref is not None:
        case["cond_X"] = float(np.linalg.cond(X_ref))
        # riccati_benchmark's own K against R⁻¹BᵀX recomputed here: should agree to rounding.
        case["rotorbeam_K_reported_vs_recomputed"] = float(
            fro(rotorbeam["K_reported"] - K_ref) / fro(K_ref))
    for tool, result in (("rotorbeam", rotorbeam), ("scipy", scipy_result),
                         ("octave", octave_result_)):
        entry = {key: value for key, value in result.items()
                 if key not in ("X", "K_reported")}
        if result["ok"]:
            entry.update(judge(problem, result["X"], None if tool == "rotorbeam" else X_ref,
                               K_ref))
            if tool != "rotorbeam" and X_ref is not None:
                entry["ratio_to_rotorbeam"] = result["median_ms"] / rotorbeam["median_ms"]
        case[tool] = entry
    return case


# --- Report --------------------------------------------------------------------------------


def fmt(value, spec):
    return "—" if value is None else format(value, spec)


def timing_table(cases):
    rows = ["| case | n | m | rotorbeam best / median [ms] | SciPy best / median [ms] | "
            "SciPy / rotorbeam | Octave best / median [ms] | Octave / rotorbeam |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for c in cases:
        cells = [c["case"], str(c["n"]), str(c["m"])]
        for tool in ("rotorbeam", "scipy", "octave"):
            t = c[tool]
            cells.append(f"{t['best_ms']:.3f} / {t['median_ms']:.3f}" if t["ok"] else "failed")
            if tool != "rotorbeam":
                cells.append(fmt(t.get("ratio_to_rotorbeam"), ".1f") + ("×" if
                             t.get("ratio_to_rotorbeam") is not None else ""))
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


def accuracy_table(cases):
    rows = ["| case | cond(X) | residual rotorbeam | residual SciPy | residual Octave | "
            "‖ΔX‖/‖X‖ SciPy | ‖ΔX‖/‖X‖ Octave | ‖ΔK‖/‖K‖ SciPy | ‖ΔK‖/‖K‖ Octave | "
            "stabilizing (rb/SciPy/Oct) | max Re λ(A−GX) rotorbeam [1/s] |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|:---:|---:|"]
    for c in cases:
        tools = [c[t] for t in ("rotorbeam", "scipy", "octave")]
        cells = [c["case"], fmt(c.get("cond_X"), ".1e")]
        cells += [fmt(t.get("residual_ld"), ".1e") if t["ok"] else "failed" for t in tools]
        cells += [fmt(t.get("dX_rel"), ".1e") for t in tools[1:]]
        cells += [fmt(t.get("dK_rel"), ".1e") for t in tools[1:]]
        cells.append("/".join(("yes" if t["stabilizing"] else "NO") if t["ok"] else "—"
                              for t in tools))
        cells.append(fmt(tools[0].get("spectral_abscissa"), ".3g"))
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


def failure_lines(cases):
    lines = []
    for c in cases:
        for tool in ("rotorbeam", "scipy", "octave"):
            t = c[tool]
            if not t["ok"]:
                lines.append(f"- {c['case']}, {tool}: {t['message']}")
            elif t.get("message"):
                lines.append(f"- {c['case']}, {tool} (solved, with a message): {t['message']}")
    return lines or ["- none"]


def markdown(cases, meta):
    return "\n".join([
        "# rotorbeam CARE solve vs SciPy and Octave",
        "",
        f"{meta['repeat']} timed solves per tool and problem after one warm-up; median = "
        "sorted(times)[R // 2]; ratios are median / rotorbeam median (> 1: rotorbeam faster). "
        f"BLAS: {meta['blas']}. SciPy {meta['scipy']}, NumPy {meta['numpy']}, Octave "
        f"{meta['octave']} with control {meta['octave_control']}. Load average before: "
        f"{meta['loadavg_before']}, after: {meta['loadavg_after']}; {meta['cpus']} CPUs.",
        "",
        "## Time per solve",
        "",
        timing_table(cases),
        "",
        "## Solutions",
        "",
        "Residual: ‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F), G = B R⁻¹ Bᵀ, "
        "evaluated here in long double for every tool's X (float64 figures in the JSON). "
        "Δ: against rotorbeam's X and K = R⁻¹BᵀX. cond(X) is large, so solutions that all "
        "have a tiny residual can still differ visibly in X; K is what the controller uses.",
        "",
        accuracy_table(cases),
        "",
        "## Failures and messages",
        "",
        *failure_lines(cases),
        "",
    ])


def blas_in_use():
    """The Debian alternative numpy, Octave and rotorbeam all link to (libblas.so.3)."""
    link = "/etc/alternatives/libblas.so.3-x86_64-linux-gnu"
    return os.path.realpath(link) if os.path.exists(link) else "unknown"


def loadavg():
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def json_ready(value):
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


# --- Main ----------------------------------------------------------------------------------


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("problems", nargs="+", type=Path, help="Riccati problem JSON files")
    parser.add_argument("--benchmark", required=True, help="path of riccati_benchmark")
    parser.add_argument("--octave", default="octave-cli",
                        help="Octave command ('none' to skip Octave)")
    parser.add_argument("--repeat", type=int, default=20, help="timed solves per tool [-]")
    parser.add_argument("--out", type=Path, default=Path("build-compare/compare_riccati"),
                        help="output path without suffix: writes OUT.md and OUT.json")
    return parser.parse_args()


def main():
    args = parse_args()
    start = time.perf_counter()
    loadavg_before = loadavg()
    problems = [load_problem(path) for path in args.problems]
    rotorbeam, scipy_results = [], []
    for path, problem in zip(args.problems, problems):
        print(f"compare_riccati: {case_name(path)} (n = {problem['A'].shape[0]}): rotorbeam, "
              "SciPy", file=sys.stderr, flush=True)
        rotorbeam.append(run_rotorbeam(args.benchmark, path, args.repeat))
        scipy_results.append(run_scipy(problem, args.repeat))
    if args.octave == "none":
        octave = {"process_wall_s": None, "version": None, "control_version": None,
                  "results": [{"ok": False, "message": "skipped (--octave none)"}
                              for _ in problems]}
    else:
        print("compare_riccati: Octave, all problems", file=sys.stderr, flush=True)
        with tempfile.TemporaryDirectory(prefix="compare_riccati_") as workdir:
            octave = run_octave(args.octave, problems, args.repeat, Path(workdir))
    cases = [compare_problem(path, problem, rb, sp, oc) for path, problem, rb, sp, oc in
             zip(args.problems, problems, rotorbeam, scipy_results, octave["results"])]
    meta = {"repeat": args.repeat, "blas": blas_in_use(), "scipy": scipy.__version__,
            "numpy": np.__version__, "python": platform.python_version(),
            "octave": octave["version"], "octave_control": octave["control_version"],
            "octave_process_wall_s": octave["process_wall_s"], "cpus": os.cpu_count(),
            "loadavg_before": loadavg_before, "loadavg_after": loadavg(),
            "longdouble_mantissa_bits": int(np.finfo(LD).nmant),
            "total_wall_s": time.perf_counter() - start}
    report = markdown(cases, meta)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text(report)
    args.out.with_suffix(".json").write_text(
        json.dumps(json_ready({"meta": meta, "cases": cases}), indent=1))
    print(report)
    print(f"compare_riccati: wrote {args.out.with_suffix('.md')} and "
          f"{args.out.with_suffix('.json')} in {meta['total_wall_s']:.1f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
