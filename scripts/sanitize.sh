#!/usr/bin/env bash
# Builds with AddressSanitizer and UndefinedBehaviorSanitizer (ROTORBEAM_SANITIZE=ON) into
# build-asan/ (or $BUILD_DIR) and runs the tests under them; the first report stops the test
# that hit it, and that test fails.
# Usage: scripts/sanitize.sh [extra ctest arguments]   CI: scripts/sanitize.sh -L 'unit|integration'
# SANITIZE_EXCLUDE: a ctest -E regex of tests to skip (default: none).
# Compiled -O1 -g1 (line tables, what a report's stack needs): measured on one test file,
# 7.5 s of compiler time against 13.5 s for RelWithDebInfo's -O2 -g and 10.8 s for Release's
# -O3; the sanitized tests run a little slower at -O1, the build is CI's longest stage.
# The no-allocation tests skip themselves here (their operator new counters and ASan's
# allocator do not mix).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build-asan}
scripts/install-dependencies.sh

# Without the Python extension: an ASan-built module cannot be loaded into Debian's python
# (the sanitizer runtime must come first), and pytest runs in scripts/test.sh.
cmake -S . -B "$build_dir" -DROTORBEAM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DROTORBEAM_BUILD_BENCHMARKS=OFF -DROTORBEAM_BUILD_PYTHON=OFF >/dev/null
cmake --build "$build_dir" -j"$(nproc)"

export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Fewer random configurations under the sanitizers (tests/cli_random_configs_test.cpp: 60).
export ROTORBEAM_SANITIZED=1
exclude=${SANITIZE_EXCLUDE:-}
cd "$build_dir"
args=(--output-on-failure -j"$(nproc)")
if [[ -n $exclude ]]; then args+=(-E "$exclude"); fi
ctest "${args[@]}" "$@"
