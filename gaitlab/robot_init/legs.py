"""The two legs of a URDF and the role of each of their joints, from the tree and the joint axes.

Feet are the two lowest end links (links below which no joint moves) at q = 0, on opposite sides
of the root's x–z plane: y > 0 is the left foot. A leg is the chain of moving joints from the last
link the two feet share (the pelvis) down to its foot; it must have six. Roles come from each
axis in the root frame at q = 0 (x roll, y pitch, z yaw, within `AXIS_TOLERANCE_DEG`): the first
three joints are the hip's yaw, roll and pitch in any order, the fourth the knee (pitch), the last
two the ankle's pitch and roll in either order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from runtime.errors import InputError, Problem
from runtime.robot.description_v2 import LEG_ROLES
from runtime.robot.side import Side
from runtime.robot.urdf_tree import UrdfTree

AXIS_TOLERANCE_DEG = 20.0
"""An axis within this angle of a root axis is taken as that axis [deg]."""

JOINTS_PER_LEG = 6
_KIND_OF_AXIS = ("roll", "pitch", "yaw")


@dataclass(frozen=True)
class LegChain:
    """One leg: joints hip → ankle as the URDF orders them, and the role map when the axes decide it."""

    side: Side
    start_link: str
    foot_link: str
    joints: tuple[str, ...]
    axis_kinds: tuple[str | None, ...]
    roles: dict[str, str] | None  # role → joint name
    undecided: str  # why `roles` is None, else ""

    @property
    def hip_order(self) -> str:
        """The hip's axis order as written, e.g. 'pitch–roll–yaw'."""
        return "–".join(kind or "?" for kind in self.axis_kinds[:3])


def axis_kind(axis_in_root: np.ndarray) -> tuple[str | None, float]:
    """('roll' | 'pitch' | 'yaw' | None, angle to the nearest root axis [deg])."""
    index = int(np.argmax(np.abs(axis_in_root)))
    angle = math.degrees(math.acos(min(1.0, abs(float(axis_in_root[index])))))
    return (_KIND_OF_AXIS[index] if angle <= AXIS_TOLERANCE_DEG else None), angle


def end_links(tree: UrdfTree) -> list[str]:
    """Links moved by a joint below which nothing moves (hands, feet, the head), in document order."""
    moves_below: dict[str, bool] = {}

    def below(link: str) -> bool:
        if link not in moves_below:
            joints = [tree.joints[j] for j in tree.child_joints[link]]
            moves_below[link] = any(j.moving or below(j.child) for j in joints)
        return moves_below[link]

    return [
        name
        for name in tree.links
        if name in tree.parent_joint and tree.joints[tree.parent_joint[name]].moving and not below(name)
    ]


def _links_on_path(tree: UrdfTree, link: str) -> list[str]:
    return [tree.root_link] + [tree.joints[j].child for j in tree.path_from_root(link)]


def find_feet(tree: UrdfTree) -> dict[Side, str]:
    """The two foot links. Raises `InputError` when the URDF has no two feet on opposite sides."""
    ends = sorted(end_links(tree), key=lambda link: tree.transform_link_to_root(link)[2, 3])
    if len(ends) < 2:
        raise InputError.single(
            tree.path, f"found {len(ends)} end link(s) ({', '.join(ends)}): a humanoid needs two feet"
        )
    a, b = ends[0], ends[1]
    ya, yb = (tree.transform_link_to_root(link)[1, 3] for link in (a, b))
    if ya * yb >= 0:
        raise InputError.single(
            tree.path,
            f"the two lowest end links '{a}' (y {ya:+.3f} m) and '{b}' (y {yb:+.3f} m) are not on opposite "
            "sides of the root: cannot tell the feet; fill in legs and feet in robot.yaml",
        )
    return {Side.LEFT: a, Side.RIGHT: b} if ya > 0 else {Side.LEFT: b, Side.RIGHT: a}


def _roles(kinds: tuple[str | None, ...], joints: tuple[str, ...]) -> tuple[dict[str, str] | None, str]:
    hip, knee, ankle = kinds[:3], kinds[3], kinds[4:]
    if (
        sorted(k or "" for k in hip) != ["pitch", "roll", "yaw"]
        or knee != "pitch"
        or sorted(k or "" for k in ankle) != ["pitch", "roll"]
    ):
        shown = ", ".join(f"{j}: {k or 'tilted'}" for j, k in zip(joints, kinds, strict=True))
        return None, (
            f"axes ({shown}) are not three hip joints (yaw, roll, pitch in any order), a knee (pitch) and two "
            "ankle joints (pitch, roll)"
        )
    roles = {f"hip_{kind}": joint for kind, joint in zip(hip, joints[:3], strict=True)}
    roles["knee"] = joints[3]
    roles.update({f"ankle_{kind}": joint for kind, joint in zip(ankle, joints[4:], strict=True)})
    return {role: roles[role] for role in LEG_ROLES}, ""


def find_legs(tree: UrdfTree) -> dict[Side, LegChain]:
    """Both legs. Raises `InputError` ("6 joints per leg required; found N in the chain from X to Y")."""
    feet = find_feet(tree)
    paths = {side: _links_on_path(tree, link) for side, link in feet.items()}
    shared = [a for a, b in zip(paths[Side.LEFT], paths[Side.RIGHT], strict=False) if a == b]
    start = shared[-1]
    legs: dict[Side, LegChain] = {}
    problems = []
    for side, foot in feet.items():
        chain = tree.path_from_root(foot)[len(shared) - 1 :]
        joints = tuple(j for j in chain if tree.joints[j].moving)
        if len(joints) != JOINTS_PER_LEG:
            first = tree.joints[joints[0]] if joints else tree.links[foot]
            message = f"{JOINTS_PER_LEG} joints per leg required; found {len(joints)} in the chain from {start} to {foot}"
            problems.append(Problem(tree.path, first.line, first.column, f"{side} leg", message))
            continue
        kinds = tuple(axis_kind(tree.axis_in_root(j))[0] for j in joints)
        roles, undecided = _roles(kinds, joints)
        legs[side] = LegChain(side, start, foot, joints, kinds, roles, undecided)
    if problems:
        raise InputError(problems)
    return legs
