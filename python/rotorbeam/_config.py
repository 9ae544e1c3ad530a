"""rotorbeam.Config: a run configuration, parsed and validated by the CLI's own code."""

from __future__ import annotations

import copy
import math
import numbers
import os
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from . import _rotorbeam
from ._errors import ConfigError

__all__ = ["Config", "toml_value", "to_toml"]

PathLike = Union[str, "os.PathLike[str]"]


def toml_value(value: Any, key: str = "value") -> str:
    """A Python value as TOML text: numbers exactly (repr), strings quoted, lists, booleans."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        number = float(value)
        if math.isnan(number):
            return "nan"
        if math.isinf(number):
            return "inf" if number > 0 else "-inf"
        return repr(number)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        escaped = "".join(ch if ch >= " " and ch != "\x7f" else "\\u%04x" % ord(ch) for ch in escaped)
        return '"' + escaped + '"'
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # NumPy arrays and scalars
        return toml_value(value.tolist(), key)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(item, key) for item in value) + "]"
    raise ConfigError(f"{key}: {value!r} ({type(value).__name__}) cannot be a configuration value; "
                      "use a number, a string, a boolean or a list of numbers")


def to_toml(sections: Mapping[str, Any]) -> str:
    """Nested dicts {section: {key: value, subsection: {...}}} as TOML text."""
    lines: List[str] = []

    def table(name: str, entries: Mapping[str, Any]) -> None:
        scalars = [(k, v) for k, v in entries.items() if not isinstance(v, Mapping)]
        tables = [(k, v) for k, v in entries.items() if isinstance(v, Mapping)]
        if name and (scalars or not tables):
            lines.append(f"[{name}]")
        for k, v in scalars:
            full = f"{name}.{k}" if name else k
            if not name:
                raise ConfigError(f"{full}: a value outside a section; keys are section.key, "
                                  "e.g. {'beam': {'alpha_deg': 5}}")
            lines.append(f"{_bare_key(k, full)} = {toml_value(v, full)}")
        if name and scalars:
            lines.append("")
        for k, v in tables:
            table(f"{name}.{_bare_key(k, k)}" if name else _bare_key(k, k), v)

    table("", sections)
    return "\n".join(lines).rstrip() + "\n"


def _bare_key(key: Any, full: str) -> str:
    text = str(key)
    if not text or not all(ch.isascii() and (ch.isalnum() or ch in "_-") for ch in text):
        raise ConfigError(f'unknown key "{full}": configuration keys are plain words (letters, digits, _ and -)')
    return text


class Config:
    """A run configuration: the CLI's TOML keys (README, "Configuration"), validated.

    Build one with ``Config()`` (every default: the paper's values, except the model of a new
    rotor: centrifugal stiffening, blade elements with BEMT inflow; the C++ library's structs
    have the same defaults), ``Config.preset("paper")`` (the paper's model and case, or
    ``"rotor"``: the presets of ``rotorbeam init --preset``), ``Config.from_toml(path)``,
    ``Config.from_toml_string(text)`` or ``Config.from_dict({"beam": {"alpha_deg": 5}})``;
    change it with ``cfg.set("beam.alpha_deg", 5)`` (the CLI's ``--set``, returning ``cfg``).
    Every change is parsed and validated by the same code as the CLI, and a bad key or value
    raises ``ConfigError`` (a ValueError) with the CLI's one-line message naming the key.
    ``cfg.to_dict()`` gives every value in use, defaults included, as the ``parameters`` of
    summary.json; ``cfg.to_toml()`` writes them as TOML that reads back to the same values.
    """

    def __init__(self, text: Union[str, bytes] = b"", *, source: str = "<config>", name: str = "run",
                 overrides: Sequence[str] = ()):
        self._text = text.encode() if isinstance(text, str) else bytes(text)
        self._source = source
        self._name = name
        self._overrides: List[str] = list(overrides)
        self._native = _rotorbeam.parse_config(self._text, self._source, self._overrides, self._name)

    # --- construction ----------------------------------------------------------------------
    @classmethod
    def from_toml(cls, path: PathLike, overrides: Iterable[str] = ()) -> "Config":
        """Reads a TOML file (as ``rotorbeam run PATH``); ``overrides`` are ``--set`` assignments."""
        overrides = list(overrides)
        native = _rotorbeam.load_config(os.fspath(path), overrides)  # the CLI's messages for a bad file
        self = cls.__new__(cls)
        self._text = Path(path).read_bytes()
        self._source = os.fspath(path)
        self._name = native.name
        self._overrides = overrides
        self._native = native
        return self

    @classmethod
    def preset(cls, name: str) -> "Config":
        """The preset ``name`` ("paper": the paper's model, flat plate, no stiffening, SDRE to
        80 rad/s; "rotor": the physical rotor spun up with a ramp): the defaults with the
        preset's overrides, as ``rotorbeam init --preset NAME`` writes them. Its overrides
        are the C++ library's (config_template.cpp), so ``cfg.overrides`` lists them."""
        if not isinstance(name, str):
            raise ConfigError(f"preset: the name must be a string, got {name!r}")
        return cls(b"", source="--set", overrides=_rotorbeam.preset_settings(name))

    @classmethod
    def from_toml_string(cls, text: str, name: str = "run", source: str = "<string>") -> "Config":
        """Parses TOML text; ``name`` is the default output folder name (a file's stem)."""
        return cls(text, source=source, name=name)

    @classmethod
    def from_dict(cls, sections: Mapping[str, Any], name: str = "run") -> "Config":
        """From nested dicts of the TOML sections: ``{"beam": {"alpha_deg": 5}, "control": {"model": {...}}}``.

        Values are numbers, strings, booleans or lists of numbers, as in a TOML file; anything
        left out takes its default. ``Config.from_dict(cfg.to_dict())`` equals ``cfg``.
        """
        if not isinstance(sections, Mapping):
            raise ConfigError(f"from_dict: expected a dict of sections, got {type(sections).__name__}")
        # Messages name the keys, without the lines of this generated text ("--set" hides them).
        return cls(to_toml(sections), source="--set", name=name)

    def copy(self) -> "Config":
        """An independent copy (``set`` on it leaves this one as it is)."""
        return copy.copy(self)

    def __copy__(self) -> "Config":
        other = Config.__new__(Config)
        other.__dict__.update(self.__dict__)
        other._overrides = list(self._overrides)
        return other

    # --- changes ---------------------------------------------------------------------------
    def set(self, key: str, value: Any) -> "Config":
        """Sets ``section.key`` to ``value`` (as ``--set key=value``) and validates; returns self.

        On a ConfigError the configuration is left as it was.
        """
        if not isinstance(key, str):
            raise ConfigError(f"set: the key must be a string section.key, got {key!r}")
        assignment = f"{key}={toml_value(value, key)}"
        overrides = self._overrides + [assignment]
        native = _rotorbeam.parse_config(self._text, self._source, overrides, self._name)
        self._overrides, self._native = overrides, native
        return self

    def update(self, values: Mapping[str, Any]) -> "Config":
        """``set`` for each ``{"section.key": value}``, all or none; returns self."""
        trial = self.copy()
        for key, value in values.items():
            trial.set(key, value)
        self._overrides, self._native = trial._overrides, trial._native
        return self

    # --- reading ---------------------------------------------------------------------------
    def to_dict(self) -> Dict[str, Dict[str, Any]]:
        """Every value in use, defaults included, by section (the keys of the TOML file)."""
        return self._native.to_json()

    def get(self, key: str) -> Any:
        """The value in use for ``section.key`` (e.g. ``cfg.get("beam.alpha_deg")``)."""
        node: Any = self.to_dict()
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise ConfigError(f'unknown key "{key}"')
            node = node[part]
        return node

    def to_toml(self, path: Optional[PathLike] = None) -> str:
        """Every value in use as TOML text (written to ``path`` too, if given)."""
        text = "# rotorbeam configuration: every value in use, defaults included\n" + to_toml(self.to_dict())
        if path is not None:
            # Atomically: a failed write leaves an existing file as it was.
            target = Path(path)
            temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
            try:
                temporary.write_text(text)
                os.replace(temporary, target)
            finally:
                temporary.unlink(missing_ok=True)
        return text

    @property
    def name(self) -> str:
        """The configuration's name: its file's stem, the default output folder's name."""
        return self._name

    @property
    def warnings(self) -> List[str]:
        """What the validation warns about (e.g. alpha past the flat plate's validity)."""
        return list(self._native.warnings)

    @property
    def overrides(self) -> List[str]:
        """The ``--set`` assignments applied so far, in order."""
        return list(self._overrides)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Config) and self.to_dict() == other.to_dict()

    def __repr__(self) -> str:
        if "_native" not in self.__dict__:
            return "<rotorbeam.Config (not parsed)>"
        d = self.to_dict()
        return (f"<rotorbeam.Config {self._name!r}: {d['discretization']['method']}, control "
                f"{d['control']['mode']}, alpha {d['beam']['alpha_deg']:g} deg, end {d['time']['end']:g} s>")
