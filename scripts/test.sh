#!/usr/bin/env bash
# Installs what is missing, builds in Release and runs the tests: ctest (the C++ tests and the
# CLI end to end), then pytest on the Python package from the build tree (python/tests, with
# Debian's /usr/bin/python3). Tiers (docs/testing.md): by default `unit` and `integration`;
#   scripts/test.sh --all    adds the `slow` tier (random configurations, long closed loops, Dask)
#   scripts/test.sh --slow   only the `slow` tier (CI runs it once after the default run)
# Prints the time of the build and of each suite.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
tiers=default
case "${1:-}" in
  "") ;;
  --all) tiers=all ;;
  --slow) tiers=slow ;;
  *) echo "usage: scripts/test.sh [--all | --slow]" >&2; exit 2 ;;
esac
scripts/install-dependencies.sh
start=$SECONDS
scripts/build.sh
echo "test.sh: build $((SECONDS - start)) s"
build_dir=$(realpath "${BUILD_DIR:-build}")
BUILD_DIR=$build_dir scripts/check_test_tiers.sh
case $tiers in
  default) ctest_tiers=(-L 'unit|integration'); pytest_tiers=(-m 'not slow') ;;
  all) ctest_tiers=(); pytest_tiers=() ;;
  slow) ctest_tiers=(-L slow); pytest_tiers=(-m slow) ;;
esac
# Both suites run; the script fails if either does.
status=0
start=$SECONDS
(cd "$build_dir" && ctest --output-on-failure -j"$(nproc)" "${ctest_tiers[@]}") || status=1
echo "test.sh: ctest ($tiers) $((SECONDS - start)) s"
if [[ ! -d $build_dir/python/rotorbeam ]]; then
  echo "test.sh: the Python extension was not built (ROTORBEAM_BUILD_PYTHON=OFF?)" >&2
  exit 1
fi
cd "$root"
start=$SECONDS
pytest_status=0
PYTHONPATH="$build_dir/python" ROTORBEAM_BUILD_DIR="$build_dir" ROTORBEAM_CLI="$build_dir/rotorbeam" \
  MPLBACKEND=Agg /usr/bin/python3 -m pytest python/tests -q -p no:cacheprovider "${pytest_tiers[@]}" ||
  pytest_status=$?
# pytest's 5: no test selected (a tier with no Python test yet) is not a failure.
if ((pytest_status != 0 && pytest_status != 5)); then status=1; fi
echo "test.sh: pytest ($tiers) $((SECONDS - start)) s"
exit "$status"
