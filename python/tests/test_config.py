"""rotorbeam.Config: the CLI's keys, validation and messages."""

import pytest

import rotorbeam
from conftest import run_cli


def test_version_and_defaults():
    assert rotorbeam.__version__.count(".") == 2
    cfg = rotorbeam.Config()
    d = cfg.to_dict()
    assert d["beam"]["alpha_deg"] == 5.0 or d["beam"]["alpha_deg"] > 0
    assert d["discretization"]["method"] == "finite-difference"
    assert d["control"]["mode"] == "open-loop"


def test_presets_are_the_init_files_presets(cli, tmp_path):
    for name in ("paper", "rotor"):
        cfg = rotorbeam.Config.preset(name)
        written = tmp_path / f"{name}.toml"
        run_cli(cli, "init", written, "--preset", name)
        assert cfg == rotorbeam.Config.from_toml(written), name
    paper = rotorbeam.Config.preset("paper")
    assert paper.get("beam.centrifugal_stiffening") is False
    assert paper.get("aerodynamics.model") == "flat-plate"
    assert paper.get("control.mode") == "sdre"
    assert rotorbeam.Config().get("aerodynamics.model") == "blade-element"
    with pytest.raises(rotorbeam.ConfigError, match='--preset "heli": unknown'):
        rotorbeam.Config.preset("heli")


def test_from_toml_reads_the_file_and_its_name(root):
    cfg = rotorbeam.Config.from_toml(root / "examples" / "assumed_modes.toml")
    assert cfg.name == "assumed_modes"
    assert cfg.get("discretization.method") == "assumed-modes"
    assert cfg.get("control.mode") == "sdre"


def test_set_validates_and_returns_the_config():
    cfg = rotorbeam.Config()
    assert cfg.set("beam.alpha_deg", 1).get("beam.alpha_deg") == 1.0
    cfg.set("discretization.method", "assumed-modes").set("control.export_riccati_at", [0, 0.5])
    assert cfg.get("control.export_riccati_at") == [0.0, 0.5]
    assert cfg.overrides == ["beam.alpha_deg=1", 'discretization.method="assumed-modes"',
                             "control.export_riccati_at=[0, 0.5]"]


@pytest.mark.parametrize("key, value, cli_value", [
    ("beam.length", -1.0, "-1.0"),
    ("beam.lenght", 1.0, "1.0"),
    ("discretization.nodes", 3, "3"),
    ("discretization.method", "spectral", "spectral"),
    ("control.mode", 5, "5"),
    ("time.output_interval", 10.0, "10.0"),
])
def test_errors_are_the_clis_and_name_the_key(cli, root, key, value, cli_value):
    config_file = root / "examples" / "open_loop.toml"
    cfg = rotorbeam.Config.from_toml(config_file)
    with pytest.raises(rotorbeam.ConfigError) as raised:
        cfg.set(key, value)
    assert isinstance(raised.value, ValueError)
    assert raised.value.key == key
    # The message is the CLI's for the same --set (stderr: "rotorbeam: error: <message>").
    completed = run_cli(cli, "modes", config_file, "--set", f"{key}={cli_value}", check=False)
    assert completed.returncode == 2
    assert completed.stderr.strip() == f"rotorbeam: error: {raised.value}"
    # A failed set leaves the configuration as it was.
    assert cfg.overrides == []


def test_file_errors_name_the_key_and_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[beam]\nalpha_deg = \"five\"\n")
    with pytest.raises(rotorbeam.ConfigError, match=r"bad.toml:2: beam.alpha_deg: expected a number") as raised:
        rotorbeam.Config.from_toml(path)
    assert raised.value.key == "beam.alpha_deg"
    with pytest.raises(rotorbeam.ConfigError, match="cannot read the configuration file"):
        rotorbeam.Config.from_toml(tmp_path / "missing.toml")


def test_from_dict_and_its_errors():
    cfg = rotorbeam.Config.from_dict({"beam": {"alpha_deg": 1}, "control": {"mode": "sdre", "model": {"modes": 2}},
                                      "discretization": {"method": "assumed-modes"}})
    assert cfg.get("beam.alpha_deg") == 1.0
    assert cfg.get("control.model.modes") == 2
    with pytest.raises(rotorbeam.ConfigError) as raised:
        rotorbeam.Config.from_dict({"beam": {"alpha_dge": 1}})
    assert str(raised.value) == 'unknown key "beam.alpha_dge"; did you mean "beam.alpha_deg"?'
    assert raised.value.key == "beam.alpha_dge"
    with pytest.raises(rotorbeam.ConfigError, match=r"unknown section \[bem\]; did you mean \[beam\]"):
        rotorbeam.Config.from_dict({"bem": {"length": 1}})
    with pytest.raises(rotorbeam.ConfigError, match=r"^beam.length = -2: must be a positive number \[m\]$"):
        rotorbeam.Config.from_dict({"beam": {"length": -2}})
    with pytest.raises(rotorbeam.ConfigError, match="cannot be a configuration value"):
        rotorbeam.Config.from_dict({"beam": {"length": object()}})


def test_to_dict_round_trips_through_toml_and_dict(tmp_path, root):
    cfg = rotorbeam.Config.from_toml(root / "examples" / "assumed_modes.toml")
    cfg.set("beam.alpha_deg", 1 / 3).set("control.export_riccati_at", [0.1, 0.25]).set("hub.mass", 1e-3)
    path = tmp_path / "again.toml"
    cfg.to_toml(path)
    again = rotorbeam.Config.from_toml(path)
    assert again.to_dict() == cfg.to_dict()  # exact doubles
    assert again == cfg
    assert rotorbeam.Config.from_dict(cfg.to_dict()) == cfg
    # The summary of a run holds the same parameters.
    assert cfg.to_dict()["beam"]["alpha_deg"] == 1 / 3


def test_copy_is_independent():
    cfg = rotorbeam.Config()
    other = cfg.copy().set("beam.alpha_deg", 2)
    assert cfg.get("beam.alpha_deg") != 2.0
    assert other.get("beam.alpha_deg") == 2.0


def test_warnings():
    # The flat plate's warning (a new configuration has blade elements, which do not warn).
    cfg = rotorbeam.Config().set("aerodynamics.model", "flat-plate").set("beam.alpha_deg", 8)
    assert any("flat-plate" in w for w in cfg.warnings)
