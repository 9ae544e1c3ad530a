#!/usr/bin/env bash
# Installs the Debian 12 packages rotorbeam needs, only those that are missing.
# Usage: scripts/install-dependencies.sh [extra-package ...]
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev          # linear algebra
  liblapack-dev liblapacke-dev libslicot-dev  # Schur forms, Sylvester, Riccati (SB02MD/SB02OD)
  nlohmann-json3-dev     # JSON output and CAREX problem files
  libtomlplusplus-dev    # configuration files
  libcli11-dev           # command line
  libfmt-dev             # number formatting in messages
  libsundials-dev        # adaptive (ARKODE) and implicit (CVODE) time integrators
  libgtest-dev libbenchmark-dev  # tests and benchmarks
  python3 python3-numpy python3-matplotlib  # figures of the paper study
  pybind11-dev python3-dev                   # the Python extension (python/)
  python3-pytest python3-scipy               # its tests (python/tests), SciPy for the CARE comparison
  python3-distributed python3-psutil             # sweeps on a Dask cluster (python/rotorbeam/sweep.py)
  valgrind                                       # scripts/memcheck.sh
  python3-venv python3-pip                       # `pip install .` into a venv (scripts/check_pip_install.sh)
  ccache                                         # the build scripts and pip's build use it when present
  "$@"
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]} == 0)); then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-dependencies: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
