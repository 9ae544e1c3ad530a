#!/usr/bin/python3
"""Compares two directories of rotorbeam outputs (scripts/reference_outputs.sh) file by file.

Every CSV cell and every JSON number agrees within a relative 1e-12 (a CSV column of its largest
magnitude, a JSON number of the larger of the two); text cells and strings agree exactly once the
directories' own paths are taken out. Times measured on the wall clock, the build's description
and files that are not CSV or JSON (figures, logs, reports) are not compared. A file in one tree
only is a difference. Prints one line per file that differs and a count; exit 1 on a difference.

    /usr/bin/python3 scripts/compare_outputs.py REFERENCE_DIR NEW_DIR [--new-keys K1,K2,...]

--new-keys names configuration keys that the new build added (every summary lists every key):
they may stand in the new tree's JSON only.
"""
import csv
import json
import math
import sys
from pathlib import Path

RELATIVE = 1e-12
# Measured, not computed: they differ from run to run.
UNCOMPARED_KEYS = {"wall_time", "real_time_factor", "solver_seconds", "mean_direct_seconds",
                   "mean_warm_seconds", "case_wall_time", "total", "sequential_estimate", "build",
                   "elapsed", "started", "finished", "seconds", "timing", "times",
                   "riccati_seconds", "solver_time"}
UNCOMPARED_COLUMNS = {"wall_time", "case_wall_time", "seconds"}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def compare_csv(ref, new, roots):
    with open(ref, newline="") as f:
        a = list(csv.reader(f))
    with open(new, newline="") as f:
        b = list(csv.reader(f))
    if len(a) != len(b) or (a and a[0] != b[0]):
        return f"header or row count differs ({len(a)} vs {len(b)} rows)"
    header = a[0] if a else []
    worst = 0.0
    for column in range(len(header)):
        if header[column] in UNCOMPARED_COLUMNS:
            continue
        xs = [row[column] if column < len(row) else "" for row in a[1:]]
        ys = [row[column] if column < len(row) else "" for row in b[1:]]
        values = [number(x) for x in xs]
        scale = max((abs(v) for v in values if v is not None and math.isfinite(v)), default=0.0) or 1.0
        for row, (x, y) in enumerate(zip(xs, ys), start=2):
            u, v = number(x), number(y)
            if u is None or v is None:
                if normalize(x, roots[0]) != normalize(y, roots[1]):
                    return f"row {row}, column {header[column]}: {x!r} vs {y!r}"
            elif not (u == v or (math.isnan(u) and math.isnan(v))):
                worst = max(worst, abs(u - v) / scale)
    if worst > RELATIVE:
        return f"largest relative difference {worst:.3g} > {RELATIVE:g}"
    return None


def normalize(text, root):
    return text.replace(str(root), "<out>")


def differences(a, b, roots, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in UNCOMPARED_KEYS:
                continue
            if key not in a and key in NEW_KEYS:
                continue
            if key not in a or key not in b:
                yield f"{path}/{key}: only in one"
            else:
                yield from differences(a[key], b[key], roots, f"{path}/{key}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, roots, f"{path}[{i}]")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not (a == b or (math.isnan(a) and math.isnan(b)) or
                abs(a - b) <= RELATIVE * max(abs(a), abs(b))):
            yield f"{path}: {a!r} vs {b!r}"
    elif isinstance(a, str) and isinstance(b, str):
        if normalize(a, roots[0]) != normalize(b, roots[1]):
            yield f"{path}: {a!r} vs {b!r}"
    elif a != b:
        yield f"{path}: {a!r} vs {b!r}"


NEW_KEYS = set()


def main():
    arguments = sys.argv[1:]
    if "--new-keys" in arguments:
        at = arguments.index("--new-keys")
        NEW_KEYS.update(arguments[at + 1].split(","))
        del arguments[at:at + 2]
    if len(arguments) != 2:
        sys.exit(__doc__)
    ref, new = Path(arguments[0]).resolve(), Path(arguments[1]).resolve()
    kinds = (".csv", ".json")
    files = {p.relative_to(ref) for p in ref.rglob("*") if p.suffix in kinds}
    files |= {p.relative_to(new) for p in new.rglob("*") if p.suffix in kinds}
    differing = 0
    for name in sorted(files):
        a, b = ref / name, new / name
        if not a.exists() or not b.exists():
            problem = "only in " + ("the new tree" if b.exists() else "the reference")
        elif name.suffix == ".csv":
            problem = compare_csv(a, b, (ref, new))
        else:
            found = list(differences(json.loads(a.read_text()), json.loads(b.read_text()), (ref, new)))
            problem = "; ".join(found[:4]) + (f" (+{len(found) - 4} more)" if len(found) > 4 else "") \
                if found else None
        if problem:
            differing += 1
            print(f"{name}: {problem}")
    print(f"compare_outputs: {len(files)} files, {differing} differ")
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
