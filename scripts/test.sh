#!/usr/bin/env bash
# Installs what is missing, builds in Release and runs the whole test suite: ctest (the C++
# tests and the CLI end to end), then pytest on the Python package from the build tree
# (python/tests, with Debian's /usr/bin/python3).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
scripts/install-dependencies.sh
scripts/build.sh
build_dir=$(realpath "${BUILD_DIR:-build}")
# Both suites run; the script fails if either does.
status=0
(cd "$build_dir" && ctest --output-on-failure -j"$(nproc)" --timeout 1500) || status=1
if ! compgen -G "$build_dir/python/rotorbeam/_rotorbeam*.so" >/dev/null; then
  echo "test.sh: the Python extension was not built (ROTORBEAM_BUILD_PYTHON=OFF?)" >&2
  exit 1
fi
cd "$root"
PYTHONPATH="$build_dir/python" ROTORBEAM_BUILD_DIR="$build_dir" ROTORBEAM_CLI="$build_dir/rotorbeam" \
  MPLBACKEND=Agg /usr/bin/python3 -m pytest python/tests -q -p no:cacheprovider || status=1
exit "$status"
