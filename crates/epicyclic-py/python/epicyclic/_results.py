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
    damping_ratios: np.ndarray
    """(n,) modal damping ratios ζ [-]: at Ω_c = 0 φᵀCφ/(2ω) of each undamped mode (exact for a
    modally damped train, e.g. C = βK gives βω/2), at Ω_c ≠ 0 −Re λ/|λ| of the gyroscopic
    eigenvalue; NaN for a rigid-body mode."""
    shapes: np.ndarray
    """(n, n) complex mode shapes as columns (``shapes[:, j]`` is mode j), rows named by
    ``dof_names``; each normalised to φᴴMφ = 1 with its largest entry real and positive. At
    Ω_c = 0 they are real (imaginary parts 0) and M-orthonormal (ΦᵀMΦ = I); at Ω_c ≠ 0 the
    gyroscopic shapes in the carrier frame."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "TrainModesResult":
        skip = ("mesh_harmonics", "shapes")
        fields = {k: d[k] for k in cls.__dataclass_fields__ if k not in skip}
        shapes = np.asarray(d["shapes_re"]) + 1j * np.asarray(d["shapes_im"])
        return cls(**fields, mesh_harmonics=json.loads(d["mesh_harmonics_json"]), shapes=shapes)

    def shape(self, mode: int) -> Dict[str, complex]:
        """Mode ``mode`` (0-based) as ``{dof name: complex amplitude}``."""
        return dict(zip(self.dof_names, self.shapes[:, mode].tolist()))


@dataclass(frozen=True)
class CampbellResult:
    """The Campbell diagram of a planetary model (:func:`epicyclic.campbell`, the library's
    ``modal::campbell``, what ``epicyclic modes --campbell MIN:MAX:COUNT`` writes to
    ``campbell.csv`` and ``campbell_lines.csv``, the same numbers)."""

    speeds_rpm: np.ndarray
    """(p,) reference speeds [r/min] (the input member's, or the carrier's without an input)."""
    carrier_speeds_rpm: np.ndarray
    """(p,) carrier speed at each point [r/min]."""
    frequencies_hz: np.ndarray
    """(p, n) natural frequencies [Hz], one row per speed, modes in ``modes()`` order."""
    reference: str
    """``input speed`` or ``carrier speed``: what ``speeds_rpm`` is the speed of."""
    lines: List[Dict[str, Any]]
    """Excitation lines (PLANETARY §6.3, §9.4), coincident ones merged and named together:
    ``name``, ``order_hz_per_rpm`` (frequency = order × speed), ``harmonic`` (mesh harmonic l,
    0 for once-per-revolution lines), ``class`` (mode class a mesh harmonic excites, or None)."""

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "CampbellResult":
        lines = [
            {"name": n, "order_hz_per_rpm": o, "harmonic": h, "class": c}
            for n, o, h, c in zip(
                d["line_names"], d["line_orders_hz_per_rpm"].tolist(), d["line_harmonics"], d["line_classes"]
            )
        ]
        return cls(
            speeds_rpm=d["speeds_rpm"],
            carrier_speeds_rpm=d["carrier_speeds_rpm"],
            frequencies_hz=d["frequencies_hz"],
            reference=d["reference"],
            lines=lines,
        )

    def frame(self):
        """The diagram as the CLI's ``campbell.csv`` table: columns ``speed_rpm``,
        ``carrier_speed_rpm``, ``mode_1_hz`` … (needs pandas)."""
        import pandas as pd

        data = {"speed_rpm": self.speeds_rpm, "carrier_speed_rpm": self.carrier_speeds_rpm}
        for j in range(self.frequencies_hz.shape[1]):
            data[f"mode_{j + 1}_hz"] = self.frequencies_hz[:, j]
        return pd.DataFrame(data)
