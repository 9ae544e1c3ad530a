#!/usr/bin/python3
"""Markdown tables from the JSON of bench/riccati_benchmark (scripts/bench.sh).

Benchmark names are <kind>/<case>, kind one of direct, warm, warm_newton, floor,
closed_loop and case one of fd11 … fd81, am1, am5 (bench/riccati_benchmark.cpp). For each
case, from the same run:
  - cold direct solve, warm update (the SDRE controller's every-step call), warm update by
    Newton–Kleinman only, and the floor (one dgees with vectors + one dtrsyl of the
    controller's order);
  - the ratios the targets of docs/performance.md are about: direct / warm (≥ 5) and
    warm / floor (≤ 3);
  - one closed-loop step (SDRE update + RK4 step) and how much faster than real time that is.
Times are CPU time, except for the warm updates: they are timed by hand around the solve
(steady clock), without the restoring of the workspace between iterations; with
repetitions, the median over the repetitions.

    /usr/bin/python3 scripts/riccati_bench_table.py build-bench/riccati_benchmark.json
"""

import json
import re
import sys

NAME = re.compile(r"^(?P<kind>direct|warm_newton|warm|floor|closed_loop)/(?P<case>(fd|am)\d+)")
SCALE_TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
CASES = ["fd11", "fd21", "fd41", "fd81", "am1", "am5"]


def load(path):
    """{(kind, case): entry} with time_us (median or only run), label, counters."""
    with open(path, encoding="utf-8") as stream:
        data = json.load(stream)
    rows = {}
    for entry in data["benchmarks"]:
        match = NAME.match(entry.get("run_name", entry["name"]))
        if not match:
            continue
        key = (match["kind"], match["case"])
        row = rows.setdefault(key, {})
        if entry.get("error_occurred"):
            row["error"] = entry.get("error_message", "error")
            continue
        kind = entry.get("aggregate_name") if entry.get("run_type") == "aggregate" else "iteration"
        if kind not in ("median", "iteration"):
            continue
        # Manually timed benchmarks (warm/…: the solve alone, without restoring the
        # workspace) report their time as real time.
        manual = "manual_time" in entry.get("run_name", entry["name"])
        time_us = entry["real_time" if manual else "cpu_time"] * SCALE_TO_US[entry.get("time_unit", "ns")]
        if kind == "median" or "time_us" not in row or time_us < row["time_us"]:
            row.update(entry)
            row["time_us"] = time_us
    return data.get("context", {}), rows


def fmt_us(value):
    if value is None:
        return "—"
    return f"{value / 1e3:.3g} ms" if value >= 1e3 else f"{value:.3g} µs"


def cell(rows, kind, case):
    row = rows.get((kind, case))
    if row is None:
        return None
    return None if "error" in row else row["time_us"]


def solver_table(rows):
    lines = [
        "| case | n | cold direct | warm update (SDRE) | how | warm, Newton–Kleinman only "
        "| floor dgees + dtrsyl | direct / warm | warm / floor |",
        "|---|---:|---:|---:|---|---:|---:|---:|---:|",
    ]
    for case in CASES:
        direct, warm = cell(rows, "direct", case), cell(rows, "warm", case)
        newton, floor = cell(rows, "warm_newton", case), cell(rows, "floor", case)
        if direct is None and warm is None:
            continue
        info = rows.get(("warm", case), {})
        n = int(rows.get(("direct", case), info).get("n", 0))
        how = info.get("label", info.get("error", ""))
        if "lyapunov_solves" in info:
            how += f"; {int(info['lyapunov_solves'])} Lyapunov solve(s)"
        ratio_dw = f"{direct / warm:.1f}×" if direct and warm else "—"
        ratio_wf = f"{warm / floor:.2f}×" if warm and floor else "—"
        lines.append(
            f"| {case} | {n} | {fmt_us(direct)} | {fmt_us(warm)} | {how} | {fmt_us(newton)} "
            f"| {fmt_us(floor)} | {ratio_dw} | {ratio_wf} |"
        )
    return "\n".join(lines)


def closed_loop_table(rows):
    lines = [
        "| case | n | step h | closed-loop step (update + RK4) | × real time | updates by |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for case in CASES:
        row = rows.get(("closed_loop", case))
        if row is None:
            continue
        if "error" in row:
            lines.append(f"| {case} | | | failed: {row['error']} | | |")
            continue
        step_us = row.get("step_us", 0.0)
        factor = step_us / row["time_us"] if row["time_us"] > 0 else float("nan")
        lines.append(
            f"| {case} | {int(row.get('n', 0))} | {step_us:.4g} µs | {fmt_us(row['time_us'])} "
            f"| {factor:.2f} | {row.get('label', '')} |"
        )
    return "\n".join(lines)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: riccati_bench_table.py RICCATI_BENCHMARK.json")
    context, rows = load(sys.argv[1])
    print(f"Riccati solves on exported SDRE updates ({context.get('date', '')}, "
          f"{context.get('num_cpus', '?')} CPUs):\n")
    print(solver_table(rows))
    print("\nClosed loop, SDRE update at every step (CPU time; × real time = h / step cost):\n")
    print(closed_loop_table(rows))


if __name__ == "__main__":
    main()
