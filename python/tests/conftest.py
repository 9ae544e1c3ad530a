"""Shared set-up of the Python tests: the package from the build tree, the built CLI, headless
matplotlib, and small configurations that run in a fraction of a second."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("ROTORBEAM_BUILD_DIR", ROOT / "build"))
os.environ.setdefault("MPLBACKEND", "Agg")

# The build tree's package (build/python/rotorbeam) unless PYTHONPATH already names one.
if (BUILD / "python" / "rotorbeam").is_dir() and not os.environ.get("PYTHONPATH"):
    sys.path.insert(0, str(BUILD / "python"))

import rotorbeam  # noqa: E402


def pytest_configure(config):
    # The test tiers (docs/testing.md): scripts/test.sh runs `-m "not slow"`, --all everything.
    config.addinivalue_line("markers", "slow: the slow tier, run by scripts/test.sh --all and CI")


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The built command-line tool (ROTORBEAM_CLI, or build/rotorbeam)."""
    path = Path(os.environ.get("ROTORBEAM_CLI", BUILD / "rotorbeam"))
    if not path.is_file():
        pytest.fail(f"the rotorbeam CLI is not built at {path} (scripts/build.sh, or set ROTORBEAM_CLI)")
    return path


def run_cli(cli_path, *arguments, check=True):
    completed = subprocess.run([str(cli_path), *map(str, arguments)], capture_output=True, text=True)
    if check and completed.returncode != 0:
        raise AssertionError(f"rotorbeam {' '.join(map(str, arguments))} failed ({completed.returncode}):\n"
                             f"{completed.stdout}{completed.stderr}")
    return completed


@pytest.fixture
def am_sdre(root):
    """AM n = 1 under SDRE control (examples/assumed_modes.toml), 0.3 s."""
    return rotorbeam.Config.from_toml(root / "examples" / "assumed_modes.toml").set("time.end", 0.3)


@pytest.fixture
def fd_open_loop(root):
    """FD N = 21, open loop with T = 0.5 N·m (examples/open_loop.toml), 0.2 s."""
    return rotorbeam.Config.from_toml(root / "examples" / "open_loop.toml").set("time.end", 0.2)
