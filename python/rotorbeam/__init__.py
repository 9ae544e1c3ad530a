"""rotorbeam: a flexible blade on a spinning, climbing hub — the C++ library from Python.

    import rotorbeam
    cfg = rotorbeam.Config.from_toml("examples/assumed_modes.toml").set("control.mode", "sdre")
    result = rotorbeam.run(cfg)                    # time series as NumPy arrays
    rotorbeam.plot.timeseries(result)

Configuration: Config (the CLI's keys, validation and messages; ConfigError naming the key).
Runs: run -> RunResult (t, h, thetadot, torque, tip_deflection, v(x, t), summary).
Analyses: modes, campbell, linearize, hover. Riccati: care, solve_continuous_are (SciPy's signature).
Controllers: Simulation (step the plant from Python), SdreController, PdController.
Figures: rotorbeam.plot (matplotlib). Docs: README.md ("Python"), docs/model.md.
Sweeps on a Dask cluster: rotorbeam.sweep(spec, client=...), python3 -m rotorbeam.sweep SPEC
(docs/sweeps.md).
"""

from . import _rotorbeam
from ._analysis import CampbellDiagram, HoverPerformance, Linearization, Modes, campbell, hover, linearize, modes
from ._config import Config
from ._control import STATE_NAMES, PdController, SdreController, Simulation
from ._errors import ConfigError, RiccatiError, RunError
from ._results import TIMESERIES_COLUMNS, RiccatiProblem, RunResult
from ._riccati import CareResult, care, care_relative_residual, solve_continuous_are, solve_riccati_differential
from ._run import run

__version__: str = _rotorbeam.__version__

__all__ = [
    "__version__", "Config", "ConfigError", "RunError", "RiccatiError",
    "run", "RunResult", "RiccatiProblem", "TIMESERIES_COLUMNS",
    "modes", "campbell", "linearize", "hover", "Modes", "CampbellDiagram", "Linearization",
    "HoverPerformance",
    "care", "solve_continuous_are", "care_relative_residual", "CareResult",
    "Simulation", "SdreController", "PdController", "STATE_NAMES", "plot", "sweep",
]


def __getattr__(name):
    # rotorbeam.plot imports matplotlib: only when asked for. rotorbeam.sweep (a callable
    # module) likewise: imported here, `python3 -m rotorbeam.sweep` would find it imported
    # before it runs (runpy's RuntimeWarning).
    if name in ("plot", "sweep"):
        import importlib

        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module 'rotorbeam' has no attribute {name!r}")
