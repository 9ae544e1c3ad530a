#!/usr/bin/env bash
# valgrind memcheck on short runs of the built tool (issue 16): a closed-loop FD run, two with
# blade elements (BEMT, uniform inflow), a short paper study, a short sweep and one CAREX
# problem through `rotorbeam care`. Any leak
# (definite or indirect) or invalid access fails the command (valgrind --error-exitcode=3),
# and this script says which. Uses the Release build (build/, or $BUILD_DIR): valgrind runs
# the optimized code that users run, 20-50 times slower.
# Usage: scripts/memcheck.sh            (from the repository; builds rotorbeam_cli first)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
scripts/install-dependencies.sh
if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build_dir" -j"$(nproc)" --target rotorbeam_cli >/dev/null
cli=$(realpath "$build_dir/rotorbeam")
scratch=$(mktemp -d /tmp/rotorbeam_memcheck_XXXXXX)
trap 'rm -rf "$scratch"' EXIT

# "possible" leaks are not errors: OpenBLAS keeps its thread buffers until exit, reachable
# through interior pointers. Definite and indirect leaks, and every invalid read, write, free
# or use of an uninitialised value, are.
valgrind=(valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite,indirect
  --show-leak-kinds=definite,indirect --error-exitcode=3 --track-origins=yes --quiet)

cat >"$scratch/sweep.toml" <<SPEC
[sweep]
base = "$PWD/examples/finite_difference.toml"
[base]
control.mode = "sdre"
time.end = 0.01
[grid]
control.omega_ref = "50:100:2"
SPEC

failed=0
check() {
  local name=$1
  shift
  local start=$SECONDS
  if "${valgrind[@]}" --log-file="$scratch/$name.log" "$cli" "$@" >"$scratch/$name.out" 2>&1; then
    echo "memcheck $name: no leak, no invalid access ($((SECONDS - start)) s)"
  else
    local status=$?
    echo "memcheck $name: FAILED (exit status $status, $((SECONDS - start)) s)"
    cat "$scratch/$name.log" "$scratch/$name.out"
    failed=1
  fi
}
total=$SECONDS
check run run examples/finite_difference.toml --set time.end=0.05 --out "$scratch/run" --quiet
# Blade elements: BEMT with its warm-started fast path, three blades on the hub (D74) and the FD
# tip load points (D35a); the uniform inflow on assumed modes.
check bemt run examples/finite_difference.toml --set aerodynamics.model=blade-element \
  --set aerodynamics.inflow=bem --set rotor.blades=3 --set discretization.tip_load_points=10 \
  --set beam.centrifugal_stiffening=true --set time.end=0.01 --out "$scratch/bemt" --quiet
check uniform run examples/assumed_modes.toml --set aerodynamics.model=blade-element \
  --set aerodynamics.inflow=uniform --set rotor.blades=2 --set time.end=0.05 \
  --out "$scratch/uniform" --quiet
check paper paper --end 0.02 --nodes 7 --jobs 2 --no-report --out "$scratch/paper"
check sweep sweep "$scratch/sweep.toml" --out "$scratch/sweep" --jobs 2 --quiet
check care care tests/data/carex/carex_1_6.json --out "$scratch/care.json"
echo "memcheck: $((SECONDS - total)) s in all"
exit $failed
