"""What the report says of each gait (checks, simulation) and of the whole run."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab.robustness import Sweep

SATURATED = 0.999
"""A playback torque peak at or above this fraction of the motor limit is marked: the guard saturated it."""


INDEX = "index.html"


@dataclass(frozen=True)
class SimulationSummary:
    """What one MuJoCo playback of a gait's table did. Lengths [m], angles [rad], ratios of limits."""

    displacement_xy_m: tuple[float, float] | None
    """Ground-truth motion of the point midway between the soles, start to end (None without ground truth)."""
    planned_xy_m: tuple[float, float]
    """Planned net displacement (table metadata) [m]."""
    heading_change_rad: float
    planned_heading_change_rad: float
    tracking_rms_rad: float
    """RMS of q_d − q over the leg joints after the start-up ramp [rad]."""
    torque_peak_ratio: float
    torque_peak_joint: str
    torque_saturation_share: tuple[tuple[str, float], ...]
    """(joint, share of the samples at ≥ 95 % of its torque limit) for every joint that reached it, worst first."""
    fell: bool
    max_slip_m: float | None
    safety_events: tuple[str, ...]
    duration_s: float
    real_time_factor: float

    @property
    def distance_m(self) -> float | None:
        """Distance walked (straight line, start to end) [m]."""
        return None if self.displacement_xy_m is None else float(np.hypot(*self.displacement_xy_m))

    @property
    def planned_distance_m(self) -> float:
        return float(np.hypot(*self.planned_xy_m))

    @property
    def ok(self) -> bool:
        """Played to the end without falling and without a safety event."""
        return not self.fell and not self.safety_events


@dataclass(frozen=True)
class GaitSummary:
    """One gait's row of the index; `page` is relative to the report folder."""

    gait: str
    page: str
    description: str
    duration_s: float
    planned_xy_m: tuple[float, float]
    planned_heading_change_rad: float
    required_static_margin_m: float
    worst_static_margin_m: float
    worst_zmp_margin_m: float
    static_torque_ratio: float
    """Peak |τ_g| / motor torque limit over the leg and other joints [1]."""
    failed_checks: tuple[str, ...]
    simulation: SimulationSummary | None
    """None when not simulated (or when the runtime refused the table: see `simulation_refused`)."""
    simulation_refused: str
    """Why the runtime refused to play the table ("" when it did not refuse or was not asked)."""
    seconds: float
    """Wall time spent on this gait, plots included [s]."""

    @property
    def planned_distance_m(self) -> float:
        return float(np.hypot(*self.planned_xy_m))

    @property
    def mean_speed_m_s(self) -> float:
        """Planned distance over duration [m/s]."""
        return self.planned_distance_m / self.duration_s

    @property
    def checks_passed(self) -> bool:
        return not self.failed_checks

    @property
    def passed(self) -> bool:
        """Every check passes, and the playback (when asked for) ran without a fall or a refusal."""
        simulation_ok = self.simulation is None or self.simulation.ok
        return self.checks_passed and simulation_ok and not self.simulation_refused


@dataclass(frozen=True)
class ReportResult:
    """A written report: its index page and the gaits it covers, in source order."""

    index: Path
    gaits: tuple[GaitSummary, ...]

    @property
    def passed(self) -> bool:
        return all(gait.passed for gait in self.gaits)


@dataclass(frozen=True)
class Job:
    source: Path
    out_dir: Path
    slug: str
    simulate: bool
    required_margin_m: float | None
    previous: tuple[str, str] | None
    """(page, gait name) of the previous gait in the index, for the navigation bar."""
    following: tuple[str, str] | None
    """(page, gait name) of the next gait in the index."""
    robustness: tuple[Sweep, ...] = ()
    """The robustness sweeps of the gait's tables (`gaitlab report --robustness`)."""
    robustness_given: bool = False
    """Robustness files were given to the report (for this gait or others)."""


@dataclass(frozen=True)
class Image:
    file: str
    """Relative to the report folder."""
    size_px: tuple[int, int]
    alt: str
    caption: str
