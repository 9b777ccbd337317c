"""A table the strategy may choose, as the strategy sees it: what it does (its net displacement),
how long it lasts, and whether it kicks.

A primitive's displacement is its table's `net_displacement`: where the robot frame R ends, expressed
in R at the start. Lengths [m], angles [rad], times [s].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

Foot = Literal["left", "right"]


@dataclass(frozen=True)
class Primitive:
    """A table the strategy may choose: its name, net displacement in R at its start, and duration.

    Attributes:
        name: the table's gait name (e.g. "step_forward").
        dx_m, dy_m, dyaw_rad: `net_displacement` of the table [m, m, rad].
        duration_s: the table's length [s].
        kick_foot: "left"/"right" for a kick table, else None.
    """

    name: str
    dx_m: float
    dy_m: float
    dyaw_rad: float
    duration_s: float
    kick_foot: Foot | None = None

    @classmethod
    def from_metadata(cls, name: str, metadata: Mapping[str, Any]) -> Primitive:
        """From a joint table's metadata (`net_displacement`, `duration_s`); a table of the gait `kick_left`
        or `kick_right` (or retimed from one) is a kick."""
        d = metadata["net_displacement"]
        gait = metadata.get("retimed_from", {}).get("gait", metadata.get("gait", name))
        foot: Foot | None = "left" if gait == "kick_left" else "right" if gait == "kick_right" else None
        return cls(
            name,
            float(d["dx_m"]),
            float(d["dy_m"]),
            float(d["dyaw_rad"]),
            float(metadata["duration_s"]),
            foot,
        )

    @property
    def translation_m(self) -> float:
        return math.hypot(self.dx_m, self.dy_m)
