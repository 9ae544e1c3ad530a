#!/usr/bin/env bash
# Writes what rotorbeam computes for the repository's examples into OUT_DIR, with the tool of
# BUILD_DIR: every examples/*.toml run, the linear analyses and the hover sweep of
# examples/finite_difference.toml, two example sweeps, the paper study (study.json and its
# cases), and the Python package's runs (the default configuration and examples/python's).
# scripts/compare_outputs.py then compares two such directories to 1e-12.
# Usage: scripts/reference_outputs.sh BUILD_DIR OUT_DIR
set -euo pipefail
cd "${ROTORBEAM_SOURCE:-$(dirname "$0")/..}"
build=$(realpath "$1")
out=$2
mkdir -p "$out"
out=$(realpath "$out")
tool=$build/rotorbeam
start=$SECONDS
for config in examples/*.toml; do
  name=$(basename "$config" .toml)
  "$tool" run "$config" --quiet --out "$out/run_$name" >/dev/null
done
fd=examples/finite_difference.toml
"$tool" modes "$fd" --speed 0,50,100 >"$out/modes.json"
"$tool" campbell "$fd" --speeds 0:200:21 --no-plot --quiet --out "$out/campbell" >/dev/null
"$tool" linearize "$fd" --speed 80 --out "$out/linearize" >/dev/null
"$tool" hover "$fd" --no-plot --quiet --out "$out/hover" >/dev/null
for spec in pitch_speed_grid soak_200; do
  "$tool" sweep "examples/sweeps/$spec.toml" --quiet --out "$out/sweep_$spec" >/dev/null
done
"$tool" paper --no-report --no-variants --out "$out/paper" >/dev/null
PYTHONPATH=$build/python MPLBACKEND=Agg /usr/bin/python3 - "$out" <<'PY'
import sys
from pathlib import Path
import numpy as np
import rotorbeam
out = Path(sys.argv[1])
runs = {
    "python_default": rotorbeam.Config().set("time.end", 0.5),
    "python_spin_up": rotorbeam.Config.from_toml("examples/assumed_modes.toml").set("time.end", 1.0),
}
for name, cfg in runs.items():
    result = rotorbeam.run(cfg, progress=False)
    columns = result.columns()
    names = list(columns)
    np.savetxt(out / f"{name}.csv", np.column_stack([columns[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.17g")
PY
echo "reference_outputs: $out in $((SECONDS - start)) s"
