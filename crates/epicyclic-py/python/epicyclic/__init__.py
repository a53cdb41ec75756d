"""epicyclic: dynamic load sharing of planetary and star gear trains with asymmetric helical teeth.

The Python front end of the Rust library (the same calls the ``epicyclic`` CLI makes, the same
numbers bit for bit)::

    import epicyclic
    model = epicyclic.Model.preset("paper").set("stage1.drive_pressure_angle_deg", 26)
    result = epicyclic.run(model)
    result.lsc                      # (stages,) stage LSC
    result.mesh_forces_n            # (samples, meshes) [N]
    epicyclic.modes(model).frequencies_hz[0]
    epicyclic.sweep(model, {"stage1.drive_pressure_angle_deg": "20:34:8"})   # DataFrame
    epicyclic.monte_carlo(model, "examples/tolerances-class5.toml", samples=10_000).stages
    planetary = epicyclic.Model.preset("lin-parker-1999").set("planet_set[0].count", 4)
    epicyclic.modes(planetary).classes  # planetary (topology-form) models: run and modes

Errors: :class:`ModelError` (a ``ValueError`` with ``.field``) for bad input,
:class:`SolveError` (a ``RuntimeError``) for a failed solve.
"""

from . import _native
from ._api import campbell, modes, run, simulate, sweep
from ._errors import EpicyclicError, ModelError, SolveError
from ._model import Model, presets
from ._monte_carlo import MonteCarloResult, monte_carlo
from ._results import CampbellResult, LoadSharing, ModesResult, RunResult, SimulationResult, TrainModesResult

__version__ = _native.__version__

__all__ = [
    "Model",
    "presets",
    "run",
    "simulate",
    "modes",
    "campbell",
    "sweep",
    "monte_carlo",
    "MonteCarloResult",
    "RunResult",
    "SimulationResult",
    "ModesResult",
    "TrainModesResult",
    "CampbellResult",
    "LoadSharing",
    "EpicyclicError",
    "ModelError",
    "SolveError",
]
