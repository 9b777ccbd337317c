"""A resolved gait: the explicit, validated phase list a phase file means."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from gaitlab.phases.posture import Posture
from gaitlab.phases.schema import DynamicSettings, IkGains, PhaseKind, Stability
from runtime.config import FieldPath
from runtime.robot.side import Side

if TYPE_CHECKING:
    from gaitlab.phases.trajectory import Trajectory


@dataclass(frozen=True)
class Phase:
    """One phase: from `start` to `end` (both in this phase's stance frame) in `duration_s` [s]."""

    name: str
    kind: PhaseKind
    stance: Side
    duration_s: float
    start: Posture
    end: Posture
    origin: FieldPath
    """Where in the phase file this phase comes from (for located errors)."""

    def contact(self, side: Side) -> bool:
        """Whether foot `side` is on the ground during this phase."""
        return side is self.stance or self.kind.both_feet_down


class Motion(Protocol):
    """A planned motion that replaces eq. (2) between the phases' postures (a dynamic gait's plan)."""

    def sample(self, gait: Gait, rate_hz: float) -> Trajectory:
        """The gait's trajectory at `rate_hz` [Hz]."""
        ...


@dataclass(frozen=True)
class Gait:
    """A phase file resolved against its robot."""

    name: str
    robot_name: str
    source: Path
    description: str
    phases: tuple[Phase, ...]
    required_static_margin_m: float
    ik_gains: IkGains
    source_sha256: str
    stability: Stability = Stability.STATIC
    dynamic: DynamicSettings | None = None
    """Planning settings of a dynamic gait (defaults filled in)."""
    motion: Motion | None = None
    """The planned motion of a dynamic gait; None samples eq. (2) between the phase postures."""
    max_torque_fraction: float = 1.0
    """A static gait's planned torques (inverse dynamics with friction) stay below this share of the limits."""

    @property
    def duration_s(self) -> float:
        return sum(phase.duration_s for phase in self.phases)
