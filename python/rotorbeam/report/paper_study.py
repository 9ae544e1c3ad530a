"""The output of `rotorbeam paper` read back (study.json, the cases' time series and beam
fields) and the report's numbers, recorded as printed: what the paper report's text and figures
(rotorbeam.report.paper, .paper_figures) and scripts/compare_studies.py share.
"""

import json
import math

import numpy as np

from ..plot import SPEED_STYLES  # continuous / dashed / dash-dot as in the paper

NUMBER_FORMAT = "%.4g"
DEGREE = math.pi / 180.0

CASE_METRICS = [
    # (key, column header with unit)
    ("final_speed", "final_speed [rad/s]"),
    ("final_speed_error_pct", "final_speed_error_pct [%]"),
    ("rise_time", "rise_time [s]"),
    ("settling_time_2pct", "settling_time_2pct [s]"),
    ("overshoot_pct", "overshoot_pct [%]"),
    ("peak_torque", "peak_torque [N·m]"),
    ("final_height", "final_height [m]"),
    ("final_climb_rate", "final_climb_rate [m/s]"),
    ("climbs", "climbs"),
    ("max_tip_over_length", "max_tip_over_length [-]"),
    ("exceeds_20pct", "exceeds_20pct"),
]
COMPARISON_METRICS = [
    ("tip_rms_diff_rel", "tip_rms_diff_rel [-]"),
    ("tip_max_diff_rel", "tip_max_diff_rel [-]"),
    ("final_height_diff", "final_height_diff [m]"),
    ("am_max_tip_over_fd_max_tip", "am_max_tip_over_fd_max_tip [-]"),
]


# As documented in include/rotorbeam/response_metrics.hpp; study.json's settings.metric_definitions,
# when present, replaces this table.
METRIC_DEFINITIONS = {
    "final_speed": "θ̇ at the end of the run [rad/s]",
    "final_speed_error_pct": "(θ̇_end − ω_d)/ω_d [%]",
    "rise_time": "time from 10 % to 90 % of ω_d [s]",
    "settling_time_2pct": "time from which θ̇ stays within ±2 % of ω_d [s]",
    "overshoot_pct": "max(0, max θ̇ − ω_d)/ω_d [%]",
    "peak_torque": "max |T| over the run [N·m]",
    "final_height, final_climb_rate": "h and ḣ at the end of the run [m, m/s]",
    "max_tip_over_length": "max |v(L, t)| / L over the run [-]",
    "tip_rms_diff_rel, tip_max_diff_rel": "RMS and max of v_AM(L, t) − v_FD(L, t) (AM interpolated linearly "
                                          "onto the FD times) over max |v_FD(L)| [-]",
    "am_max_tip_over_fd_max_tip": "max |v_AM(L)| / max |v_FD(L)| [-]",
}

# --------------------------------------------------------------------------------------------
# Numbers: every number printed goes through Numbers.put, which formats it and records it.


def format_number(value):
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and math.isnan(value):
            return "nan"
        return NUMBER_FORMAT % value
    return str(value)


class Numbers:
    """The numbers of the report, as values (for report_numbers.json) and as printed."""

    def __init__(self, format_value=None):
        self.values = {}
        self.printed = {}
        self.format_value = format_value or format_number  # how a value is printed

    def put(self, value, *path):
        text = self.format_value(value)
        for store, item in ((self.values, value), (self.printed, text)):
            node = store
            for key in path[:-1]:
                node = node.setdefault(str(key), {})
            node[str(path[-1])] = item
        return text


def clean_json(value):
    """NaN and infinities are not JSON: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: clean_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [clean_json(v) for v in value]
    return value


# --------------------------------------------------------------------------------------------
# Input


def read_csv(path):
    """Header and float rows of a CSV file; rows that do not parse (a run cut off mid-line) are
    dropped. Returns (names, array) or None when the file is missing or has no data row."""
    try:
        with open(path, encoding="utf-8") as handle:
            header = handle.readline().strip().split(",")
            rows = []
            for line in handle:
                fields = line.strip().split(",")
                if len(fields) != len(header):
                    continue
                try:
                    rows.append([float(f) for f in fields])
                except ValueError:
                    continue
    except OSError:
        return None
    if not rows:
        return None
    return header, np.array(rows)


class CaseData:
    """A case of study.json with its time series (loaded on first use)."""

    def __init__(self, directory, entry):
        self.entry = entry
        self.id = entry["id"]
        self.alpha = float(entry["alpha_deg"])
        self.omega = float(entry["omega_ref"])
        self.method = entry.get("method", "")
        self.variant = entry.get("variant", "")
        self.status = entry.get("status", "unknown")
        self.metrics = entry.get("metrics") or {}
        self.path = directory / entry.get("dir", "cases/" + self.id)
        self._series = None
        self._beam = None

    @property
    def ok(self):
        return self.status == "ok"

    @property
    def is_fd(self):
        return self.method == "finite-difference"

    def metric(self, key):
        return self.metrics.get(key)

    def series(self):
        """dict column -> array from timeseries.csv, or None."""
        if self._series is None:
            table = read_csv(self.path / "timeseries.csv")
            self._series = {} if table is None else {n: table[1][:, i] for i, n in enumerate(table[0])}
        return self._series or None

    def beam(self):
        """(t, x, v[t, x]) from beam.csv, or None."""
        if self._beam is None:
            table = read_csv(self.path / "beam.csv")
            if table is None:
                self._beam = ()
            else:
                names, data = table
                try:
                    stations = np.array([float(n) for n in names[1:]])
                except ValueError:
                    stations = np.arange(len(names) - 1, dtype=float)
                self._beam = (data[:, 0], stations, data[:, 1:])
        return self._beam or None

    def label_suffix(self):
        if self.ok:
            return ""
        s = self.series()
        if s is None:
            return f" ({self.status}, no data)"
        return f" ({self.status} at t = {s['t'][-1]:.3g} s)"


class Study:
    def __init__(self, directory):
        self.directory = directory
        with open(directory / "study.json", encoding="utf-8") as handle:
            self.json = json.load(handle)
        self.settings = self.json.get("settings", {})
        self.parameters = self.settings.get("parameters", {})
        self.cases = [CaseData(directory, c) for c in self.json.get("cases", [])]
        self.by_id = {c.id: c for c in self.cases}
        self.comparisons = self.json.get("comparisons", [])
        self.alphas = sorted({c.alpha for c in self.cases})
        self.omegas = sorted({c.omega for c in self.cases})
        self.hover = {}
        for key, value in (self.json.get("hover_angular_velocity") or {}).items():
            try:
                self.hover[float(key)] = value
            except ValueError:
                pass

    @property
    def stiffened(self):
        """Whether the cases ran with centrifugal stiffening (docs/model.md §11)."""
        return bool(self.param("beam", "centrifugal_stiffening", False))

    @property
    def blade_element(self):
        """Whether the cases ran with blade elements (docs/model.md §13) instead of the flat plate."""
        return self.param("aerodynamics", "model", "flat-plate") == "blade-element"

    @property
    def model(self):
        """paper / stiffened / physical: study.json's settings.model, or what its parameters say."""
        if self.settings.get("model"):
            return self.settings["model"]
        if self.blade_element:
            return "blade-element"
        return "stiffened" if self.stiffened else "paper"

    def model_text(self):
        """One sentence on the model, from the parameters actually run."""
        structure = ("with centrifugal stiffening (docs/model.md §11)" if self.stiffened
                     else "without centrifugal stiffening (the paper's)")
        if self.blade_element:
            aero = self.parameters.get("aerodynamics", {})
            rotor = self.parameters.get("rotor", {})
            air = (f"blade elements (docs/model.md §13) with inflow `{aero.get('inflow')}`, "
                   f"tip loss {'on' if aero.get('tip_loss') else 'off'}, polar `{aero.get('polar')}`, "
                   f"{rotor.get('blades', 1)} blade(s), twist {rotor.get('twist_deg', 0)}°")
        else:
            air = "the paper's flat-plate strip theory (docs/model.md §4)"
        return f"Model `{self.model}`: the beam {structure}; the air loads from {air}."

    def find(self, alpha, omega, method, variant):
        for c in self.cases:
            if c.alpha == alpha and c.omega == omega and c.method == method and c.variant == variant:
                return c
        return None

    def comparison(self, alpha, omega, variant):
        for c in self.comparisons:
            if float(c["alpha_deg"]) == alpha and float(c["omega_ref"]) == omega and c["variant"] == variant:
                return c
        return None

    def speed_style(self, omega):
        return SPEED_STYLES[self.omegas.index(omega) % len(SPEED_STYLES)]

    def param(self, section, key, default=None):
        return (self.parameters.get(section) or {}).get(key, default)


def g(value):
    """%g for numbers that only appear in figures (not in the report)."""
    return "%g" % value


def alpha_key(alpha):
    return g(alpha)


def comparison_key(comparison):
    return f"alpha{g(float(comparison['alpha_deg']))}_omega{g(float(comparison['omega_ref']))}_{comparison['variant']}"


# --------------------------------------------------------------------------------------------
