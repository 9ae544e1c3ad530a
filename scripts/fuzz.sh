#!/usr/bin/env bash
# Fuzzes each parser of user input with libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer for [seconds] each (default 60): the configuration parser and
# validator (fuzz/config_fuzzer.cpp), the polar CSV reader (fuzz/polar_csv_fuzzer.cpp), the
# sweep specification parser with the expansion of small sweeps (fuzz/sweep_spec_fuzzer.cpp),
# the prescribed hub's speed table reader (fuzz/speed_table_fuzzer.cpp) and the blade property
# table's reader (fuzz/section_properties_csv_fuzzer.cpp).
# Usage: scripts/fuzz.sh [seconds]      BUILD_DIR (default build-fuzz), FUZZ_JOBS (default 1)
# A finding (a crash, an exception other than rotorbeam::InputError, a sanitizer report, a
# hang, a leak) stops the run with a non-zero status and leaves the input in
# $BUILD_DIR/fuzz/findings/; reproduce it with: $BUILD_DIR/fuzz/config_fuzzer <that file>.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
build_dir=$(realpath -m "${BUILD_DIR:-build-fuzz}")
jobs=${FUZZ_JOBS:-1}
scripts/install-dependencies.sh clang libclang-rt-14-dev

# -O1 with line tables only: what a finding's stack needs, at about half the compile time of
# RelWithDebInfo's -O2 -g (scripts/sanitize.sh).
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DROTORBEAM_FUZZ=ON -DROTORBEAM_BUILD_TESTS=OFF -DROTORBEAM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build_dir" --target config_fuzzer polar_csv_fuzzer sweep_spec_fuzzer \
  speed_table_fuzzer section_properties_csv_fuzzer -j"$(nproc)"

# The seed corpora (fuzz/corpus*/) stay as committed; what the fuzzer learns goes to a working
# corpus in the build folder, kept between runs.
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
parallel=()
if ((jobs > 1)); then parallel=(-jobs="$jobs" -workers="$jobs"); fi
findings="$build_dir/fuzz/findings"
mkdir -p "$findings"
cd "$build_dir/fuzz"
fuzz() {  # fuzz TARGET DICTIONARY SEED_CORPUS
  local target=$1 dictionary=$2 seeds=$3
  local work_corpus="$build_dir/fuzz/corpus-$target"
  mkdir -p "$work_corpus"
  echo "fuzz: $target for $seconds s"
  "./$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
    -dict="$dictionary" -artifact_prefix="$findings/" -print_final_stats=1 \
    "${parallel[@]}" "$work_corpus" "$seeds"
}
fuzz config_fuzzer "$root/fuzz/config.dict" "$root/fuzz/corpus"
fuzz polar_csv_fuzzer "$root/fuzz/polar_csv.dict" "$root/fuzz/corpus_polar"
fuzz sweep_spec_fuzzer "$root/fuzz/sweep_spec.dict" "$root/fuzz/corpus_sweep"
fuzz speed_table_fuzzer "$root/fuzz/speed_table.dict" "$root/fuzz/corpus_speed"
fuzz section_properties_csv_fuzzer "$root/fuzz/section_properties_csv.dict" \
  "$root/fuzz/corpus_section"
