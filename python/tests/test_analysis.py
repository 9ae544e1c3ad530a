"""modes, campbell, linearize against the CLI's output."""

import json

import numpy as np
import pytest

import rotorbeam
from conftest import run_cli


def test_modes_at_rest_and_at_speed(cli, root):
    config_file = root / "examples" / "finite_difference.toml"
    cfg = rotorbeam.Config.from_toml(config_file)
    at_rest = rotorbeam.modes(cfg)
    printed = json.loads(run_cli(cli, "modes", config_file).stdout)
    assert at_rest.method == printed["method"] == "finite-difference"
    assert np.array_equal(at_rest.omega, printed["omega_rad_s"])
    assert np.allclose(at_rest.frequency_hz, printed["frequency_hz"], rtol=1e-15)
    spinning = rotorbeam.modes(cfg, speed=[0, 80])
    printed = json.loads(run_cli(cli, "modes", config_file, "--speed", "0,80").stdout)
    assert spinning.omega.shape == (2, len(at_rest.omega))
    for row, entry in zip(spinning.omega, printed):
        assert np.array_equal(row, np.array([np.nan if w is None else w for w in entry["omega_rad_s"]]),
                              equal_nan=True)
    with pytest.raises(rotorbeam.ConfigError, match="speed"):
        rotorbeam.modes(cfg, speed=-1)


def test_campbell_matches_the_cli(cli, root, tmp_path):
    config_file = root / "examples" / "assumed_modes.toml"
    cfg = rotorbeam.Config.from_toml(config_file).set("discretization.modes", 3)
    diagram = rotorbeam.campbell(cfg, np.linspace(0, 150, 31), modes=3)
    run_cli(cli, "campbell", config_file, "--set", "discretization.modes=3", "--speeds", "0:150:31", "--no-plot",
            "--out", tmp_path)
    written = json.loads((tmp_path / "campbell.json").read_text())
    assert np.array_equal(diagram.speeds, written["speeds_rad_s"])
    assert diagram.crossings == written["crossings"]
    assert diagram.divergences == written["divergences"]
    assert diagram.omega.shape == (31, 3)
    assert not diagram.interrupted
    # The modes are named and followed by shape; the one flatwise field carries all the energy.
    assert diagram.labels == ["flatwise 1", "flatwise 2", "flatwise 3"]
    assert [m["label"] for m in written["mode_labels"]] == diagram.labels
    assert diagram.participation["flatwise"].shape == (31, 3)
    assert np.allclose(diagram.participation["flatwise"], 1.0, rtol=0, atol=1e-12)
    assert min(m["min_tracking_mac"] for m in diagram.mode_labels) > 0.99
    with pytest.raises(rotorbeam.ConfigError, match="--speeds: must increase"):
        rotorbeam.campbell(cfg, [2, 1])


def test_linearize_matches_the_cli(cli, root, tmp_path):
    config_file = root / "examples" / "assumed_modes.toml"
    cfg = rotorbeam.Config.from_toml(config_file)
    lin = rotorbeam.linearize(cfg, 80.0)
    A, B, eigenvalues = lin
    run_cli(cli, "linearize", config_file, "--speed", "80", "--no-plot", "--out", tmp_path)
    written = json.loads((tmp_path / "linearization.json").read_text())
    assert np.array_equal(A, np.array(written["A"]))
    assert np.array_equal(B, np.array(written["B"]))
    listed = [complex(m["re"], m["im"]) for m in written["open_loop"]]
    assert np.array_equal(eigenvalues[eigenvalues.imag >= 0], listed)
    assert len(eigenvalues) == A.shape[0]
    assert lin.modes == written["open_loop"] and lin.closed_loop_modes == written["closed_loop"]
    assert np.array_equal(lin.gain, np.array(written["gain"]))
    # The eigenvalues are those of A.
    assert np.allclose(np.sort_complex(np.linalg.eigvals(A)), np.sort_complex(eigenvalues), rtol=1e-6, atol=1e-6)
    assert rotorbeam.linearize(cfg).speed == cfg.get("control.omega_ref")
