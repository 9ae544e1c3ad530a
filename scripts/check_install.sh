#!/usr/bin/env bash
# Installs rotorbeam from the build folder into a temporary prefix, builds examples/cpp against
# it with find_package(rotorbeam) — installed headers and libraries only — and runs it; runs the
# installed tool with --plot (its figures come from <prefix>/share/rotorbeam/python); then
# imports the installed Python package (when the build has it) from outside the source tree.
# Usage: scripts/check_install.sh      (BUILD_DIR, default build: an existing Release build)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=${BUILD_DIR:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S examples/cpp -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" -j"$(nproc)" >/dev/null
echo "check_install: examples/cpp built against $work/prefix; running it"
"$work/build/spin_up"
package=$work/prefix/share/rotorbeam/python/rotorbeam
[[ -f $package/plot/__main__.py && -f $package/report/__main__.py ]] ||
  { echo "check_install: the figure and report modules are not installed in $package" >&2; exit 1; }
(cd / && "$work/prefix/bin/rotorbeam" run "$root/examples/open_loop.toml" --set time.end=0.05 --plot \
  --out "$work/run" >/dev/null)
[[ -s $work/run/figures/overview.png ]] || { echo "check_install: the installed tool drew no figure" >&2; exit 1; }
echo "check_install: the installed rotorbeam drew its figures with $package"
site=$(cmake -L -N "$build_dir" 2>/dev/null | sed -n 's/^ROTORBEAM_PYTHON_INSTALL_DIR:STRING=//p')
if [[ -n $site && -d $work/prefix/$site/rotorbeam ]]; then
  (cd / && PYTHONPATH="$work/prefix/$site" /usr/bin/python3 -c \
    'import rotorbeam; r = rotorbeam.run({"time": {"end": 0.01}}, progress=False); assert r.ok
print("check_install: Python package", rotorbeam.__version__, "imported from", rotorbeam.__file__)')
fi
