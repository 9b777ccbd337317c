"""One phase retimed by toppra (seidel): its settings, toppra's constant-acceleration solution
evaluated as a timing s(t), and what limited it."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from gaitlab.model.stability import SupportPolygon
from gaitlab.retime.constraints import (
    ACTIVE_UTILISATION,
    CONSTRAINT_NAMES,
    KinematicLimits,
    ZmpModelName,
    excursion_coefficients,
    torque_coefficients,
    zmp_coefficients,
)
from gaitlab.retime.path import PathDynamics, PhasePath
from runtime.robot.model import Robot

OutputName = Literal["constant_acceleration", "spline"]


@dataclass(frozen=True)
class PhaseSettings:
    """What a phase is retimed with: limit factor and ZMP margin [m]."""

    limit_scale: float
    zmp_margin_m: float
    zmp_excursion_m: float = math.inf


@dataclass(frozen=True)
class PathTiming:
    """s(t) of a toppra solution: s̈ constant over each grid interval, as toppra discretises it
    (x_{i+1} = x_i + 2 Δs_i u_i), so the interpolation-discretised constraints hold at both ends of
    every interval. s [s of original progress], ṡ [1], s̈ [1/s], t [s]."""

    s: np.ndarray
    """(N + 1,) gridpoints."""
    sd: np.ndarray
    """(N + 1,) ṡ at the gridpoints."""
    sdd: np.ndarray
    """(N,) s̈ over each interval."""
    t: np.ndarray
    """(N + 1,) time at the gridpoints, t[0] = 0."""

    @classmethod
    def of(cls, s: np.ndarray, sd: np.ndarray) -> PathTiming:
        """From toppra's gridpoints and path velocities: s̈_i = (ṡ²_i+1 − ṡ²_i)/(2 Δs_i) and
        Δt_i = 2 Δs_i / (ṡ_i + ṡ_i+1), as `toppra.parametrizer.ParametrizeConstAccel`."""
        x = sd**2
        step = np.diff(s)
        sdd = np.diff(x) / (2 * step)
        mean = sd[1:] + sd[:-1]
        dt = np.where(
            mean > 1e-12,
            2 * step / np.maximum(mean, 1e-12),
            np.sqrt(2 * step / np.maximum(np.abs(sdd), 1e-12)),
        )
        return cls(s, sd, sdd, np.r_[0.0, np.cumsum(dt)])

    @property
    def duration_s(self) -> float:
        return float(self.t[-1])

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, ṡ, s̈) at times t ∈ [0, duration] [s]."""
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.sdd) - 1)
        tau = np.asarray(t) - self.t[i]
        sd = np.maximum(self.sd[i] + self.sdd[i] * tau, 0.0)
        s = np.minimum(self.s[i] + self.sd[i] * tau + 0.5 * self.sdd[i] * tau**2, self.s[-1])
        return s, sd, self.sdd[i]


@dataclass(frozen=True)
class PhaseSolution:
    """toppra's answer for one phase."""

    path: PhasePath
    settings: PhaseSettings
    duration_s: float
    """Retimed duration before rounding to the sample period [s]."""
    timing: PathTiming | None
    """s(t), or None for a hold."""
    spline: Any
    """toppra's `ParametrizeSpline` q_leg(t) (only with output="spline")."""
    active: dict[str, int]
    """Grid intervals limited by each constraint (utilisation ≥ ACTIVE_UTILISATION), and "none"."""
    toppra_s: float
    error: str = ""
    discretization: str = "interpolation"
    """How toppra discretised the torque and ZMP constraints ("collocation" after a seidel failure)."""
    kept: str = ""
    """Why the phase keeps its designed timing (its samples are the original ones), or ""."""

    @classmethod
    def designed(cls, path: PhasePath, settings: PhaseSettings, why: str) -> PhaseSolution:
        """The phase at its designed timing, and why it is not retimed."""
        return cls(path, settings, path.phase.duration_s, None, None, {}, 0.0, kept=why)


def retime_phase(
    path: PhasePath,
    along: PathDynamics | None,
    robot: Robot,
    kinematic: KinematicLimits,
    polygon: SupportPolygon,
    settings: PhaseSettings,
    zmp_model: ZmpModelName,
    output: OutputName = "constant_acceleration",
    torque_fraction: float = 1.0,
) -> PhaseSolution:
    """The time-optimal rest-to-rest timing of one phase under every constraint (toppra, seidel);
    the torques within `torque_fraction` of the motor limits (the gait's `max_torque_fraction`)."""
    if path.hold or along is None:
        return PhaseSolution(path, settings, path.phase.duration_s, None, None, {}, 0.0)
    import toppra.algorithm
    import toppra.parametrizer

    started = time.perf_counter()
    velocity = settings.limit_scale * kinematic.velocity_rad_s
    acceleration = settings.limit_scale * kinematic.acceleration_rad_s2
    dq, ddq = path.derivatives
    coefficients = {
        "torque": torque_coefficients(path, along, robot, settings.limit_scale * torque_fraction, velocity),
        "zmp": zmp_coefficients(along, polygon, settings.zmp_margin_m, zmp_model),
    }
    names = {
        "torque": "joint torque (inverse dynamics on the stance sole)",
        "zmp": f"ZMP in the support polygon by {settings.zmp_margin_m} m",
    }
    if math.isfinite(settings.zmp_excursion_m):
        coefficients["excursion"] = excursion_coefficients(along, settings.zmp_excursion_m, zmp_model)
        names["excursion"] = f"ZMP within {settings.zmp_excursion_m} m of the CoM"
    for interpolate in (True, False):
        # Interpolation adds each interval's end copy of every row; on some phases the near-duplicate
        # rows make the seidel LP return NaN (FailUncontrollable with rest feasible): then collocate.
        constraints = [
            *kinematic.constraints(settings.limit_scale),
            *(coefficients[key].toppra(label, interpolate) for key, label in names.items()),
        ]
        instance = toppra.algorithm.TOPPRA(
            constraints, path.spline, gridpoints=path.s_grid, solver_wrapper="seidel"
        )
        instance.compute_parameterization(0.0, 0.0)
        data = instance.problem_data
        if data.return_code == toppra.algorithm.ParameterizationReturnCode.Ok or any(
            k.broken_at_rest() for k in coefficients.values()
        ):
            break
    ok = data.return_code == toppra.algorithm.ParameterizationReturnCode.Ok
    spline = None
    if ok and output == "spline":
        spline = toppra.parametrizer.ParametrizeSpline(path.spline, data.gridpoints, data.sd_vec)
    toppra_s = time.perf_counter() - started
    if not ok:
        broken = [name for name, k in coefficients.items() if k.broken_at_rest()]
        error = (
            f"broken even at rest by the {' and '.join(broken)} constraint"
            if broken
            else f"toppra: {data.return_code}"
        )
        return PhaseSolution(path, settings, math.nan, None, None, {}, toppra_s, error)
    timing = PathTiming.of(path.s_grid, np.asarray(data.sd_vec, dtype=float))
    # Each interval is constrained at both ends (interpolation): (u_i, x_i) at s_i, (u_i, x_i+1) at s_i+1.
    u = np.r_[timing.sdd, timing.sdd]
    x = np.r_[timing.sd[:-1], timing.sd[1:]] ** 2
    ends = np.r_[np.arange(len(timing.sdd)), np.arange(1, len(timing.sd))]
    use = {
        "velocity": (np.abs(dq[ends]) / velocity).max(axis=1) * np.sqrt(x),
        "acceleration": (np.abs(dq[ends] * u[:, None] + ddq[ends] * x[:, None]) / acceleration).max(axis=1),
        "torque": coefficients["torque"].utilisation(ends, u, x),
        "zmp": coefficients["zmp"].utilisation(ends, u, x),
    }
    use["excursion"] = (
        coefficients["excursion"].utilisation(ends, u, x) if "excursion" in coefficients else np.zeros(len(u))
    )
    intervals = len(timing.sdd)
    use = {name: np.maximum(value[:intervals], value[intervals:]) for name, value in use.items()}
    stacked = np.column_stack([use[name] for name in CONSTRAINT_NAMES])
    winner = np.argmax(stacked, axis=1)
    limited = stacked.max(axis=1) >= ACTIVE_UTILISATION
    active = {name: int(np.sum(limited & (winner == k))) for k, name in enumerate(CONSTRAINT_NAMES)}
    active["none"] = int(np.sum(~limited))
    scheme = "interpolation" if interpolate else "collocation"
    if spline is not None:
        duration = float(spline.path_interval[1])
        return PhaseSolution(path, settings, duration, timing, spline, active, toppra_s, "", scheme)
    return PhaseSolution(path, settings, timing.duration_s, timing, None, active, toppra_s, "", scheme)


@dataclass(frozen=True)
class PhaseRetiming:
    """What happened to one phase."""

    name: str
    kind: str
    stance: str
    original_duration_s: float
    retimed_duration_s: float
    gridpoints: int
    active: dict[str, int]
    """Grid intervals whose binding constraint is each of velocity, acceleration, torque, zmp (and none)."""
    limit_scale: float
    zmp_margin_m: float
    zmp_excursion_m: float
    hold: bool
    discretization: str = "interpolation"
    kept: str = ""
    """Why the phase keeps its designed timing, or "" (retimed)."""

    @property
    def speedup(self) -> float:
        """Original duration / retimed duration."""
        return self.original_duration_s / self.retimed_duration_s

    @property
    def limiting(self) -> str:
        """The constraint binding at most gridpoints ("hold" for a phase without motion)."""
        if self.hold:
            return "hold"
        if self.kept:
            return "designed"
        counted = {k: v for k, v in self.active.items() if k != "none"}
        return max(counted, key=lambda k: counted[k]) if any(counted.values()) else "none"
