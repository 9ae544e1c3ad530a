#!/usr/bin/env bash
# Shows that a change changed no number: builds another commit (default HEAD~1) and this
# checkout (the CLI and the Python extension), writes the outputs of scripts/reference_outputs.sh
# (every example run, the linear analyses, two example sweeps, the paper study, the Python runs)
# with each, and compares them with scripts/compare_outputs.py: every CSV and JSON number within
# a relative 1e-12, wall-clock times aside.
# Usage: scripts/compare_runs.sh [REV]       Exit status 0 when every output agrees.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
rev=${1:-HEAD~1}
work=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$work/ref" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
git worktree add -q --detach "$work/ref" "$rev"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
build() {  # build SOURCE BUILD_DIR
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DROTORBEAM_BUILD_TESTS=OFF \
    -DROTORBEAM_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
  cmake --build "$2" --target rotorbeam_cli _rotorbeam -j"$(nproc)" >/dev/null
}
echo "compare_runs: building $rev and this checkout"
build "$work/ref" "$work/ref-build"
build "$root" "$work/new-build"
# The same cases for both: this checkout's list, each tool on this checkout's examples.
scripts/reference_outputs.sh "$work/ref-build" "$work/out/ref"
scripts/reference_outputs.sh "$work/new-build" "$work/out/new"
/usr/bin/python3 scripts/compare_outputs.py "$work/out/ref" "$work/out/new"
