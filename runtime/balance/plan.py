"""What the stabilizer tracks, per row of the player's reference (start-up ramp included), taken from
the tables once before a run.

Every quantity is relative to a sole, in that sole's heading frame (x along the sole, y to its left,
z up), so that it does not depend on where the gait's world frame lies: the planned CoM relative to
each sole and its rate, the planned split of the vertical load between the feet and each foot's
planned centre of pressure (the table's per-sole contact forces and centres of pressure, format
version 2: the same split its inverse-dynamics feed-forward was computed with), the planned height and heading of each sole, and the time left
until each swinging foot is planned down. Tables that follow each other have their own world frames;
`frame_yaw_rad` says how each row's frame is turned against the first table's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controllers import stabilizer as law
from runtime.table import JointTable

SOLE_KEYS = ("transform_left_sole_to_world", "transform_right_sole_to_world")


@dataclass(frozen=True)
class BalancePlan:
    """Per reference row (n rows): feet in the order left, right."""

    contact: np.ndarray
    """(n, 2) bool planned contact."""
    com_in_sole_m: np.ndarray
    """(n, 2, 3) planned CoM relative to each sole, in the sole's heading frame [m]."""
    com_rate_in_sole_m_s: np.ndarray
    """(n, 2, 2) its horizontal rate [m/s]."""
    right_share: np.ndarray
    """(n,) planned share of the vertical load on the right foot (0 on the left foot alone)."""
    cop_in_sole_m: np.ndarray
    """(n, 2, 2) planned centre of pressure of each foot in its sole frame [m] (0 when not loaded)."""
    sole_position_m: np.ndarray
    """(n, 2, 3) planned sole positions in the row's world frame [m]."""
    sole_yaw_rad: np.ndarray
    """(n, 2) planned sole headings in the row's world frame [rad]."""
    time_to_touchdown_s: np.ndarray
    """(n, 2) time until the foot is planned down (0 while it is) [s]."""
    landing_position_m: np.ndarray
    """(n, 2, 3) where each foot is planned down next (where it is while down), row's world frame [m]."""
    swing_progress: np.ndarray
    """(n, 2) share of its swing a swinging foot has done (0 at lift-off, 1 at touchdown; 1 while down)."""
    frame_yaw_rad: np.ndarray
    """(n,) heading of the row's world frame in the first table's [rad]."""
    com_accel_in_world_m_s2: np.ndarray
    """(n, 3) planned CoM acceleration (what the accelerometer sees besides gravity) [m/s²]."""

    @classmethod
    def of(cls, tables: list[JointTable], ramp_rows: int, period_s: float) -> BalancePlan:
        """The plan of `tables` played in order after `ramp_rows` rows of start-up ramp."""
        parts: list[dict[str, np.ndarray]] = []
        yaw = 0.0
        for index, table in enumerate(tables):
            rows = slice(1 if index else 0, None)  # a joined table starts where the previous ended
            part = _table_plan(table, period_s, yaw)
            parts.append({name: value[rows] for name, value in part.items()})
            yaw += float(table.metadata["net_displacement"]["dyaw_rad"])
        ramp = {name: np.repeat(value[:1], ramp_rows, axis=0) for name, value in parts[0].items()}
        ramp["com_rate_in_sole_m_s"] = np.zeros_like(ramp["com_rate_in_sole_m_s"])
        ramp["com_accel_in_world_m_s2"] = np.zeros_like(ramp["com_accel_in_world_m_s2"])
        joined = {name: np.concatenate([ramp[name], *(p[name] for p in parts)]) for name in ramp}
        return cls(**joined)

    def __len__(self) -> int:
        return len(self.contact)

    def packed(self) -> np.ndarray:
        """(n, ROW.size): each row as the compiled stabilizer reads it (`controllers.stabilizer.ROW`)."""
        return law.pack_rows(len(self), {name: getattr(self, name) for name in law.ROW_FIELDS})


def _table_plan(table: JointTable, period_s: float, frame_yaw_rad: float) -> dict[str, np.ndarray]:
    arrays = table.arrays
    n = len(table)
    contact = np.column_stack([arrays["contact_left"], arrays["contact_right"]]).astype(bool)
    com = arrays["position_com_in_world_m"]
    poses = np.stack([arrays[key] for key in SOLE_KEYS], axis=1)  # (n, 2, 4, 4)
    position = poses[:, :, :3, 3]
    yaw = np.arctan2(poses[:, :, 1, 0], poses[:, :, 0, 0])
    com_in_sole = np.stack([_in_heading(com - position[:, j], yaw[:, j]) for j in range(2)], axis=1)
    rate = np.gradient(com_in_sole[:, :, :2], period_s, axis=0)
    share, cop = _load_split(arrays, position, yaw)
    touchdown = _rows_to_touchdown(contact)
    liftoff = _rows_since_liftoff(contact)
    return {
        "contact": contact,
        "com_in_sole_m": com_in_sole,
        "com_rate_in_sole_m_s": rate,
        "right_share": share,
        "cop_in_sole_m": cop,
        "sole_position_m": position,
        "sole_yaw_rad": yaw,
        "time_to_touchdown_s": touchdown * period_s,
        "swing_progress": np.where(contact, 1.0, liftoff / np.maximum(liftoff + touchdown, 1)),
        "landing_position_m": np.stack(
            [position[np.minimum(np.arange(n) + touchdown[:, j], n - 1), j] for j in range(2)], axis=1
        ),
        "frame_yaw_rad": np.full(n, frame_yaw_rad),
        "com_accel_in_world_m_s2": _world_accel(com, period_s, frame_yaw_rad),
    }


def _in_heading(vector_in_world: np.ndarray, yaw_rad: np.ndarray) -> np.ndarray:
    """(n, 3) world vectors in the frames turned by `yaw_rad` (n,) about z."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    x, y = vector_in_world[:, 0], vector_in_world[:, 1]
    return np.column_stack([c * x + s * y, -s * x + c * y, vector_in_world[:, 2]])


def _load_split(
    arrays: dict[str, np.ndarray], position: np.ndarray, yaw: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Right foot's share of the planned vertical load (n,) and each foot's planned centre of
    pressure in its sole heading frame (n, 2, 2) [m], from the table's per-sole columns."""
    vertical = np.column_stack(
        [arrays["force_left_in_world_N"][:, 2], arrays["force_right_in_world_N"][:, 2]]
    )
    total = vertical.sum(axis=1)
    share = np.where(total > 0.0, vertical[:, 1] / np.where(total > 0.0, total, 1.0), 0.0)
    cop = np.stack(
        [
            _in_heading(arrays[key] - position[:, j], yaw[:, j])[:, :2] * (vertical[:, j, None] > 0.0)
            for j, key in enumerate(("cop_left_in_world_m", "cop_right_in_world_m"))
        ],
        axis=1,
    )
    return share, cop


def _rows_to_touchdown(contact: np.ndarray) -> np.ndarray:
    """(n, 2) rows until each foot's next planned contact (0 in contact; to the end if none)."""
    n = len(contact)
    out = np.zeros(contact.shape, dtype=int)
    rows = np.arange(n)
    for j in range(2):
        down = np.flatnonzero(contact[:, j])
        following = np.searchsorted(down, rows)
        next_down = np.where(following < len(down), down[np.minimum(following, len(down) - 1)], n)
        out[:, j] = next_down - rows
    return out


def _rows_since_liftoff(contact: np.ndarray) -> np.ndarray:
    """(n, 2) rows since each foot last left the ground (0 in contact)."""
    n = len(contact)
    out = np.zeros(contact.shape, dtype=int)
    rows = np.arange(n)
    for j in range(2):
        down = np.flatnonzero(contact[:, j])
        before = np.searchsorted(down, rows, side="right") - 1
        last_down = np.where(before >= 0, down[np.maximum(before, 0)], -1)
        out[:, j] = np.where(contact[:, j], 0, rows - last_down)
    return out


def _world_accel(com: np.ndarray, period_s: float, frame_yaw_rad: float) -> np.ndarray:
    """Planned CoM acceleration turned into the first table's frame [m/s²]."""
    accel = np.gradient(np.gradient(com, period_s, axis=0), period_s, axis=0)
    c, s = np.cos(frame_yaw_rad), np.sin(frame_yaw_rad)
    return np.column_stack(
        [c * accel[:, 0] - s * accel[:, 1], s * accel[:, 0] + c * accel[:, 1], accel[:, 2]]
    )
