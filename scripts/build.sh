#!/usr/bin/env bash
# Configures and builds rotorbeam in Release into build/ (or $BUILD_DIR); extra arguments go to
# the configure step. Compiles through ccache when it is installed (scripts/install-dependencies.sh
# installs it): a second build of the same sources (pip install ., another build folder) then
# takes the objects from the cache.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
