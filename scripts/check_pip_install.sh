#!/usr/bin/env bash
# `pip install .` as a Python user does it, checked (a CI step): a fresh venv of Debian's
# /usr/bin/python3 with its site packages (NumPy, SciPy, matplotlib, pytest from Debian),
# `pip install --no-index .` from this checkout (the in-tree backend builds with CMake in
# build/pip, or $ROTORBEAM_PIP_BUILD_DIR; no package index), then, from outside the source tree:
# the Python test suite against the installed package and its `rotorbeam` command
# (ROTORBEAM_TEST_INSTALLED=1, python/tests/conftest.py), and a `rotorbeam run --plot` through
# the entry point. Prints the time of each step.
# Usage: scripts/check_pip_install.sh [pytest arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$SECONDS

/usr/bin/python3 -m venv --system-site-packages "$work/venv"
python=$work/venv/bin/python
step=$SECONDS
"$python" -m pip install --no-index --disable-pip-version-check --quiet "$root"
install_time=$((SECONDS - step))
echo "check_pip_install: pip install . took ${install_time} s"

cd "$work"  # outside the source tree: the installed package, not python/ or build/python
"$python" -c 'import rotorbeam, sys
assert "/venv/" in rotorbeam.__file__, rotorbeam.__file__
r = rotorbeam.run({"time": {"end": 0.01}}, progress=False); assert r.ok
print("check_pip_install: rotorbeam", rotorbeam.__version__, "from", rotorbeam.__file__)'
"$work/venv/bin/rotorbeam" --version

step=$SECONDS
ROTORBEAM_TEST_INSTALLED=1 MPLBACKEND=Agg "$python" -m pytest "$root/python/tests" -q -p no:cacheprovider "$@"
test_time=$((SECONDS - step))

"$work/venv/bin/rotorbeam" run "$root/examples/open_loop.toml" --set time.end=0.1 --plot --out "$work/run" >/dev/null
for figure in overview beam; do
  [[ -s $work/run/figures/$figure.png ]] || { echo "check_pip_install: no $figure.png" >&2; exit 1; }
done
echo "check_pip_install: rotorbeam run --plot through the entry point drew $work/run/figures/{overview,beam}.png"
echo "check_pip_install: passed in $((SECONDS - start)) s (pip install ${install_time} s, pytest ${test_time} s)"
