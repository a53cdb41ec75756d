"""Result classes of `run`, `simulate` and `modes`. Arrays are numpy, SI units."""

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

__all__ = ["LoadSharing", "RunResult", "SimulationResult", "ModesResult", "TrainModesResult"]


@dataclass(frozen=True)
class LoadSharing:
    """Load sharing over the analysis window (MODEL.md §7). ``S`` stages (2), ``N`` stars. For a
    planetary (topology-form) model, ``S`` is the number of mesh groups (a central gear and its
    planets, PLANETARY.md) and ``N`` the largest planet count; a group with fewer planets has its
    rows padded with NaN.

    The LSC of star *i* at time *t* is ``N F_i(t) / Σ_j F_j(t)`` over the stage's meshes; the stage
    LSC Ω_k is the largest instantaneous LSC of any star in the window."""

    lsc: np.ndarray
    """(S,) stage LSC Ω_k [-]."""
    peak_lsc: np.ndarray
    """(S,) ``N max F / Σ⟨F⟩`` [-]."""
    star_max: np.ndarray
    """(S, N) largest instantaneous LSC of each star [-]."""
    star_min: np.ndarray
    """(S, N) smallest instantaneous LSC of each star [-]."""
    star_max_time_s: np.ndarray
    """(S, N) time of each star's largest LSC [s]."""
    star_min_time_s: np.ndarray
    """(S, N) time of each star's smallest LSC [s]."""
    mean_force_n: np.ndarray
    """(S, N) window mean of each star's mesh force [N]."""
    max_force_n: np.ndarray
    """(S, N) largest mesh force of each star [N]."""
    nominal_force_n: np.ndarray
    """(S,) analytic mean mesh force of the error-free train [N]."""
    mean_output_torque_nm: float
    """Window mean of the torque delivered to the output [N·m]."""
    window_s: Tuple[float, float]
    """Analysis window (t₀, t₁) [s]."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> Optional["LoadSharing"]:
        if "lsc" not in d:
            return None
        return cls(**{k: d[k] for k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class _History:
    times_s: np.ndarray
    """(T,) sample times [s]."""
    mesh_forces_n: np.ndarray
    """(T, M) mesh force of every mesh at every sample [N]; columns named by ``mesh_names``."""
    mesh_names: List[str]
    """(M,) ``stage{k}_star{i}``, 1-based, the column order of ``mesh_forces_n``."""
    stage_names: List[str]
    """(S,) stage names."""
    sharing: Optional[LoadSharing]
    """Load sharing over the window, or ``None`` when undefined (see ``sharing_error``)."""
    summary: Dict[str, Any]
    """The JSON summary the CLI prints with ``--format json``, as a dict."""

    # shortcuts to the load sharing
    @property
    def lsc(self) -> np.ndarray:
        """(S,) stage LSC Ω_k (raises :class:`SolveError` when the load sharing is undefined)."""
        return self._sharing().lsc

    @property
    def star_max(self) -> np.ndarray:
        """(S, N) largest instantaneous LSC of each star."""
        return self._sharing().star_max

    @property
    def star_min(self) -> np.ndarray:
        """(S, N) smallest instantaneous LSC of each star."""
        return self._sharing().star_min

    def lsc_history(self) -> np.ndarray:
        """(T, M) instantaneous LSC of every mesh, ``N F_i / Σ_j F_j`` within its stage (the
        ``lsc_stage{k}_star{i}`` columns of the CLI's ``timeseries.csv``)."""
        f = self.mesh_forces_n
        out = np.empty_like(f)
        stages = [int(name[5 : name.index("_")]) for name in self.mesh_names]
        for k in sorted(set(stages)):
            cols = [j for j, s in enumerate(stages) if s == k]
            block = f[:, cols]
            out[:, cols] = len(cols) * block / block.sum(axis=1, keepdims=True)
        return out

    def _sharing(self) -> LoadSharing:
        if self.sharing is None:
            from ._errors import SolveError

            raise SolveError(f"load sharing undefined: {self.summary.get('sharing_error')}")
        return self.sharing


@dataclass(frozen=True)
class RunResult(_History):
    """The exact periodic steady state (:func:`epicyclic.run`): one common period sampled
    uniformly (T samples, end point excluded), M = S·N meshes."""

    period_s: float = 0.0
    """Common period of the steady state [s]."""
    wall_time_s: float = 0.0
    """Wall-clock time of the library's run (validation, assembly, solve, load sharing) [s]."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "RunResult":
        return cls(**_history(d), period_s=d["period_s"], wall_time_s=d["wall_time_s"])


@dataclass(frozen=True)
class SimulationResult(_History):
    """A time integration (:func:`epicyclic.simulate`): T output samples from the window start
    on, M meshes."""

    sharing_error: Optional[str] = None
    """Why the load sharing is undefined, when it is."""
    stop: str = "Completed"
    """Why the integration stopped (``Completed``)."""
    stats: Dict[str, Any] = field(default_factory=dict)
    """Solver statistics: ``accepted_steps``, ``rejected_steps``, ``rhs_evaluations``,
    ``factorizations``, ``newton_iterations``, ``samples``, ``wall_time_s``, ``t_final_s``."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "SimulationResult":
        h = _history(d)
        solver = h["summary"]["solver"]
        return cls(**h, sharing_error=d.get("sharing_error"), stop=solver["stop"], stats=solver["stats"])


def _history(d: Dict[str, Any]) -> Dict[str, Any]:
    return dict(
        times_s=d["times_s"],
        mesh_forces_n=d["mesh_forces_n"],
        mesh_names=list(d["mesh_names"]),
        stage_names=list(d["stage_names"]),
        sharing=LoadSharing._from(d),
        summary=json.loads(d["summary_json"]),
    )


@dataclass(frozen=True)
class ModesResult:
    """Undamped modes of the linearised model, lowest first (:func:`epicyclic.modes`); n DOFs,
    n modes. Damping quantities come from the damped eigenproblem matched to each mode (NaN when
    no damped mode matched)."""

    frequencies_hz: np.ndarray
    """(n,) natural frequencies [Hz]."""
    damping_ratios: np.ndarray
    """(n,) modal damping ratios ζ [-]."""
    damped_frequencies_hz: np.ndarray
    """(n,) damped natural frequencies [Hz]."""
    decay_time_constants_s: np.ndarray
    """(n,) decay time constants 1/(ζω) [s]."""
    classes: List[str]
    """(n,) mode class (``rotational``, ``translational``, ``star``, ...)."""
    multiplicities: List[int]
    """(n,) multiplicity of each mode's frequency group."""
    groups: List[int]
    """(n,) 0-based index of each mode's frequency group."""
    shapes: np.ndarray
    """(n, n) mode shapes as columns (``shapes[:, j]`` is mode j), rows named by ``dof_names``."""
    dof_names: List[str]
    """(n,) degree-of-freedom names (``u_ring``, ``x_p1_2``, ...)."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "ModesResult":
        return cls(**{k: d[k] for k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class TrainModesResult:
    """Modes of a planetary (topology-form) model (:func:`epicyclic.modes`, the library's
    ``modal::train_modes``, what ``epicyclic modes`` prints): n DOFs, n modes ascending,
    rigid-body modes first at 0 Hz. At a carrier speed Ω_c ≠ 0 the frequencies are those of the
    gyroscopic eigenproblem in the carrier frame."""

    frequencies_hz: np.ndarray
    """(n,) natural frequencies [Hz]."""
    classes: List[str]
    """(n,) mode class: ``rigid-body``, ``rotational``, ``translational``, ``planet``, ``mixed``
    (PLANETARY.md §8)."""
    multiplicities: List[int]
    """(n,) number of modes of each mode's frequency group."""
    groups: List[int]
    """(n,) 0-based index of each mode's frequency group."""
    whirls: List[Optional[str]]
    """(n,) ``forward``/``backward`` whirl of a translational mode at Ω_c ≠ 0, else ``None``."""
    rigid_body_modes: int
    """Number of rigid-body (0 Hz) modes."""
    carrier_speed_rpm: float
    """Carrier speed of the system analysed [r/min]."""
    max_real_part_ratio: float
    """Largest |Re λ| / |λ| of the gyroscopic eigenvalues [-] (round-off for an undamped train)."""
    dof_names: List[str]
    """(n,) degree-of-freedom names."""
    mesh_harmonics: List[Dict[str, Any]]
    """PLANETARY §9.4: per toothed mesh group, the mode class that each mesh harmonic 1..5
    excites (the ``mesh_harmonics`` of ``epicyclic modes --format json``)."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "TrainModesResult":
        fields = {k: d[k] for k in cls.__dataclass_fields__ if k != "mesh_harmonics"}
        return cls(**fields, mesh_harmonics=json.loads(d["mesh_harmonics_json"]))
