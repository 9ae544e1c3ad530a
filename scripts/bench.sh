#!/usr/bin/env bash
# Builds the benchmarks in Release (into build-bench/) and runs them; prints Markdown tables
# whose ratios all come from the same run (docs/performance.md):
#   dynamics_benchmark  x → ẋ, ∂f/∂x, ∂f/∂u, RK4 step against the FD mesh and the mode count
#   riccati_benchmark   cold/warm Riccati solves on exported SDRE updates, their floor
#                       (dgees + dtrsyl), and one closed-loop step with the controller
#
#   scripts/bench.sh                                   # everything, 5 repetitions
#   scripts/bench.sh dynamics                          # one of the two
#   scripts/bench.sh riccati --benchmark_filter='fd21' # extra arguments go to the benchmark
#   BENCH_REPETITIONS=10 BENCH_MIN_TIME=0.5 scripts/bench.sh
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BENCH_BUILD_DIR:-${root}/build-bench}"
repetitions="${BENCH_REPETITIONS:-5}"
min_time="${BENCH_MIN_TIME:-0.1}"  # [s] per repetition (Google Benchmark 1.7 syntax)

suites=(dynamics riccati)
if [[ $# -gt 0 && ( $1 == dynamics || $1 == riccati ) ]]; then
  suites=("$1")
  shift
fi

cmake -S "${root}" -B "${build}" -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=()
for suite in "${suites[@]}"; do targets+=("${suite}_benchmark"); done
cmake --build "${build}" --target "${targets[@]}" -j2

for suite in "${suites[@]}"; do
  json="${build}/${suite}_benchmark.json"
  echo "== ${suite}: load before the run: $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min), $(nproc) CPUs"
  "${build}/bench/${suite}_benchmark" \
    --benchmark_repetitions="${repetitions}" \
    --benchmark_min_time="${min_time}" \
    --benchmark_enable_random_interleaving=true \
    --benchmark_report_aggregates_only=true \
    --benchmark_out="${json}" --benchmark_out_format=json \
    "$@"
  echo
  table_script="${root}/scripts/bench_table.py"
  [[ ${suite} == riccati ]] && table_script="${root}/scripts/riccati_bench_table.py"
  /usr/bin/python3 "${table_script}" "${json}" | tee "${build}/${suite}_benchmark.md"
done
