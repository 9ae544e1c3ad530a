"""Figures (headless matplotlib), the CLI's figures drawn with them (python3 -m rotorbeam.plot),
the figure and report modules without the compiled extension, and examples/python/."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import rotorbeam  # noqa: E402
import rotorbeam.plot  # noqa: E402
from conftest import run_cli  # noqa: E402


def test_figures_of_a_run(am_sdre, tmp_path):
    result = rotorbeam.run(am_sdre, progress=False)
    fig = rotorbeam.plot.timeseries(result)
    assert len(fig.axes) == 4
    rotorbeam.plot.timeseries(result, axes=fig.axes, label="again", linestyle="--")
    fig.savefig(tmp_path / "t.png")
    rotorbeam.plot.beam(result).savefig(tmp_path / "b.png")
    plt.close("all")
    assert (tmp_path / "t.png").stat().st_size > 10000 and (tmp_path / "b.png").stat().st_size > 10000


def test_campbell_and_stability_figures(am_sdre, tmp_path):
    cfg = am_sdre.copy().set("discretization.modes", 3)
    rotorbeam.plot.campbell(rotorbeam.campbell(cfg, np.linspace(0, 150, 31))).savefig(tmp_path / "c.png")
    rotorbeam.plot.stability(rotorbeam.linearize(cfg, 80.0)).savefig(tmp_path / "s.png")
    plt.close("all")
    assert (tmp_path / "c.png").stat().st_size > 10000 and (tmp_path / "s.png").stat().st_size > 10000


def test_the_cli_draws_its_analysis_figures_with_the_package(cli, root, tmp_path):
    config_file = root / "examples" / "assumed_modes.toml"
    run_cli(cli, "campbell", config_file, "--set", "discretization.modes=3", "--speeds", "0:150:31",
            "--compare-stiffening", "--out", tmp_path / "c")
    assert (tmp_path / "c" / "campbell.png").stat().st_size > 10000
    run_cli(cli, "linearize", config_file, "--out", tmp_path / "l")
    assert (tmp_path / "l" / "stability.png").stat().st_size > 10000


def run_example(root, name, *arguments):
    # The package under test (the build tree's, or the one PYTHONPATH names).
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(rotorbeam.__file__))))
    completed = subprocess.run([sys.executable, str(root / "examples" / "python" / name), *map(str, arguments)],
                               capture_output=True, text=True, env=env, cwd=root)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    return completed.stdout


def test_example_spin_up(root, tmp_path):
    out = run_example(root, "spin_up.py", "--end", "0.5", "--out", tmp_path)
    assert out.startswith("ok: ")
    assert (tmp_path / "spin_up_timeseries.png").is_file() and (tmp_path / "spin_up_beam.png").is_file()


def test_example_pd_vs_sdre(root, tmp_path):
    out = run_example(root, "pd_vs_sdre.py", "--end", "0.5", "--out", tmp_path)
    assert "PD (Python, rotorbeam.run)" in out and (tmp_path / "pd_vs_sdre.png").is_file()


def test_example_care_vs_scipy(root):
    out = run_example(root, "care_vs_scipy.py", "--end", "0.05")
    assert "exported 2 problems" in out
    assert out.count("certificate") == 2 + len(list((root / "bench" / "data" / "fd21").glob("*.json")))


def _package_without_extension(tmp_path):
    """A copy of the package under test without the compiled module (and without the tool)."""
    source = Path(rotorbeam.__file__).parent
    target = tmp_path / "pure" / "rotorbeam"
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("_rotorbeam*.so", "_bin", "__pycache__"))
    return tmp_path / "pure"


def test_figure_and_report_modules_work_without_the_extension(tmp_path):
    folder = _package_without_extension(tmp_path)
    environment = dict(os.environ, PYTHONPATH=str(folder), MPLBACKEND="Agg")
    code = """
import sys, rotorbeam, rotorbeam.plot, rotorbeam.plot.analysis, rotorbeam.report.paper, rotorbeam.report.sweep
assert "rotorbeam._rotorbeam" not in sys.modules
try:
    rotorbeam.run
except ImportError as error:
    print("refused:", error)
"""
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=environment,
                               cwd=tmp_path)
    assert completed.returncode == 0, completed.stderr
    assert "refused: rotorbeam.run needs the compiled extension rotorbeam._rotorbeam" in completed.stdout
    for module, usage in (("rotorbeam.plot", "python3 -m rotorbeam.plot run RUN_DIR OUT_DIR"),
                          ("rotorbeam.report", "python3 -m rotorbeam.report paper DIR | sweep DIR")):
        completed = subprocess.run([sys.executable, "-m", module, "nonsense"], capture_output=True, text=True,
                                   env=environment, cwd=tmp_path)
        assert completed.returncode == 2 and usage in completed.stderr, completed.stderr


def test_run_figures_from_files_without_the_extension(am_sdre, tmp_path):
    # What `rotorbeam plot` runs, on files written by a run of the library.
    result = rotorbeam.run(am_sdre.copy().set("time.end", 0.1), out=tmp_path / "run", progress=False)
    assert result.ok
    environment = dict(os.environ, PYTHONPATH=str(_package_without_extension(tmp_path)))
    completed = subprocess.run([sys.executable, "-m", "rotorbeam.plot", "run", str(tmp_path / "run"),
                                str(tmp_path / "figures")], capture_output=True, text=True, env=environment)
    assert completed.returncode == 0, completed.stderr
    for name in ("overview.png", "beam.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 10000
