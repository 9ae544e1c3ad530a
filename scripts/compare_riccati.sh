#!/usr/bin/env bash
# rotorbeam's direct Riccati solve against SciPy's solve_continuous_are and Octave's care, on
# the same exported SDRE matrices, in one run (scripts/compare_riccati.py does the work).
#
# Usage: scripts/compare_riccati.sh [--repeat N] [--no-fd81] [PROBLEM.json ...]
#   --repeat N   timed solves per tool and problem (default 20)
#   --no-fd81    skip generating and solving the FD N = 81 problem (n = 162)
#   PROBLEM.json problems to compare instead of the default list below
# Environment: COMPARE_BUILD_DIR (default build-compare), OCTAVE (default octave).
# Writes $COMPARE_BUILD_DIR/compare_riccati.{md,json} and prints the tables.
#
# Default problems, one SDRE update per case: the t = 0.5 s update of bench/data/{fd11,fd21,
# fd41,am1,am5} (mid-run, past the ramp: what riccati_benchmark times), and the t = 0 update
# of FD N = 81, exported here by a 0.5 ms run (reaching t = 0.5 s at N = 81 takes minutes).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${COMPARE_BUILD_DIR:-$root/build-compare}
octave=${OCTAVE:-octave}
repeat=20
with_fd81=1
problems=()
while (($#)); do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --no-fd81) with_fd81=0; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) problems+=("$1"); shift ;;
  esac
done

"$root/scripts/install-dependencies.sh" python3-scipy octave octave-control

echo "compare_riccati: building into $build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DROTORBEAM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target riccati_benchmark rotorbeam_cli

if ((${#problems[@]} == 0)); then
  for case in fd11 fd21 fd41 am1 am5; do
    problems+=("$root/bench/data/$case/riccati_t=0.5.json")
  done
  if ((with_fd81)); then
    # The export lands in the run's output directory; the directory name is the case name.
    fd81_dir=$build/compare_riccati_data/fd81
    echo "compare_riccati: exporting the FD N = 81 problem into $fd81_dir"
    (cd "$root" && "$build/rotorbeam" run examples/finite_difference.toml \
      --set discretization.nodes=81 --set time.end=0.0005 --set time.output_interval=0.0005 \
      --export-riccati 0 --out "$fd81_dir" --overwrite)
    problems+=("$fd81_dir/riccati_t=0.json")
  fi
fi

echo "compare_riccati: load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs," \
  "$repeat solves per tool and problem"
/usr/bin/python3 "$root/scripts/compare_riccati.py" \
  --benchmark "$build/bench/riccati_benchmark" --octave "$octave" --repeat "$repeat" \
  --out "$build/compare_riccati" "${problems[@]}"
