"""rotorbeam: a flexible blade on a spinning, climbing hub — the C++ library from Python.

    import rotorbeam
    cfg = rotorbeam.Config.from_toml("examples/assumed_modes.toml").set("control.mode", "sdre")
    result = rotorbeam.run(cfg)                    # time series as NumPy arrays
    rotorbeam.plot.timeseries(result)

Configuration: Config (the CLI's keys, validation and messages; ConfigError naming the key).
Runs: run -> RunResult (t, h, thetadot, torque, tip_deflection, v(x, t), summary).
Analyses: modes, campbell, linearize, hover. Riccati: care, solve_continuous_are (SciPy's signature).
Controllers: Simulation (step the plant from Python), SdreController, PdController.
Figures: rotorbeam.plot (matplotlib); reports of the paper study and of sweeps: rotorbeam.report
(both also work without the compiled extension). Docs: README.md ("Python"), docs/model.md.
Sweeps on a Dask cluster: rotorbeam.sweep(spec, client=...), python3 -m rotorbeam.sweep SPEC
(docs/sweeps.md).
"""

try:
    from ._rotorbeam import __version__ as _extension_version  # also binds rotorbeam._rotorbeam
except ImportError as error:
    # The figure and report modules (rotorbeam.plot, rotorbeam.report; NumPy and matplotlib
    # only) work without the compiled extension, e.g. for a CLI installed without it; every
    # name of the library then raises an ImportError saying why (__getattr__ below).
    _rotorbeam_import_error: "ImportError | None" = error
else:
    _rotorbeam_import_error = None
    from ._analysis import (CampbellDiagram, HoverPerformance, Linearization, Modes, campbell, hover, linearize,
                            modes)
    from ._config import Config
    from ._control import STATE_NAMES, PdController, SdreController, Simulation
    from ._errors import ConfigError, RiccatiError, RunError
    from ._results import TIMESERIES_COLUMNS, RiccatiProblem, RunResult
    from ._riccati import (CareResult, care, care_relative_residual, solve_continuous_are,
                           solve_riccati_differential)
    from ._run import run

_PURE_PYTHON_MODULES = ("plot", "report", "sweep")

__all__ = [
    "__version__", "Config", "ConfigError", "RunError", "RiccatiError",
    "run", "RunResult", "RiccatiProblem", "TIMESERIES_COLUMNS",
    "modes", "campbell", "linearize", "hover", "Modes", "CampbellDiagram", "Linearization",
    "HoverPerformance",
    "care", "solve_continuous_are", "care_relative_residual", "CareResult", "solve_riccati_differential",
    "Simulation", "SdreController", "PdController", "STATE_NAMES", *_PURE_PYTHON_MODULES,
]


def _version_without_extension() -> str:
    from importlib import metadata

    try:
        return metadata.version("rotorbeam")  # an installed distribution (pip install .)
    except metadata.PackageNotFoundError:
        return "unknown"


__version__: str = _extension_version if _rotorbeam_import_error is None else _version_without_extension()


def __getattr__(name):
    # rotorbeam.plot and rotorbeam.report import matplotlib: only when asked for.
    # rotorbeam.sweep (a callable module) likewise: imported here, `python3 -m rotorbeam.sweep`
    # would find it imported before it runs (runpy's RuntimeWarning).
    if name in _PURE_PYTHON_MODULES:
        import importlib

        return importlib.import_module("." + name, __name__)
    if _rotorbeam_import_error is not None and (name in __all__ or name == "_rotorbeam"):
        raise ImportError(f"rotorbeam.{name} needs the compiled extension rotorbeam._rotorbeam, which does not "
                          f"import ({_rotorbeam_import_error}); rotorbeam.plot and rotorbeam.report work "
                          "without it") from _rotorbeam_import_error
    raise AttributeError(f"module 'rotorbeam' has no attribute {name!r}")
