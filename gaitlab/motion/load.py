"""Load a keyframe motion (`motion: keyframes`, `gaitlab.motion.schema`): validate it against its robot
and resolve every keyframe to a full joint vector. Bad input is an `InputError` located at the
offending key (file:line:column: field: message)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab.motion.schema import KeyframeFile, StartsFrom
from gaitlab.phases.load import _robot, _robot_reference
from runtime import resources
from runtime.config import YamlDocument, load_yaml, validate
from runtime.errors import InputError, Problem, did_you_mean
from runtime.robot.model import Robot
from runtime.robot.side import SIDES, Side

LIMIT_SLACK_DEG = 1e-9


@dataclass(frozen=True)
class Keyframe:
    """A resolved keyframe. Angles [rad], times [s]."""

    name: str
    time_s: float
    """When the keyframe is reached, from the start of the motion."""
    duration_s: float
    """From the previous keyframe (0 for the first)."""
    q_rad: np.ndarray
    """(nq,) joint angles, robot joint order."""
    rpy_torso_in_world_rad: np.ndarray
    contacts: tuple[str, ...]
    """Links on the ground while moving to this keyframe (the first one's: at the start)."""
    tips: bool = False
    """The move to this keyframe is a controlled tip-over (a roll)."""


@dataclass(frozen=True)
class Motion:
    """A keyframe motion resolved against its robot."""

    name: str
    robot_name: str
    source: Path
    description: str
    starts_from: StartsFrom
    friction_coefficient: float
    keyframes: tuple[Keyframe, ...]
    source_sha256: str
    dynamics: str = "quasi_static"
    """`quasi_static` (the declared contacts' torques) or `simulated` (MuJoCo's, `gaitlab.motion.simulated`)."""

    @property
    def duration_s(self) -> float:
        return self.keyframes[-1].time_s


def is_keyframe_file(document: YamlDocument) -> bool:
    """Whether a YAML document is a keyframe motion (its top level says `motion: keyframes`)."""
    return isinstance(document.data, dict) and "motion" in document.data


def foot_links(robot: Robot) -> dict[str, Side]:
    """The link each sole frame is fixed to, and its side."""
    return {robot.resolved.soles[side].link: side for side in SIDES}


def contact_links(robot: Robot) -> list[str]:
    """Links a keyframe may declare on the ground: those with collision shapes, and the feet."""
    return sorted(
        {name for name, link in robot.tree.links.items() if link.collisions} | set(foot_links(robot))
    )


def load_motion(path: Path | str, text: bytes | None = None) -> Motion:
    """Read and resolve a keyframe file (or its contents `text`, named `path`)."""
    path = Path(path)
    document = load_yaml(path, text)
    return motion_from_spec(validate(KeyframeFile, document), document, text)


def motion_from_spec(spec: KeyframeFile, document: YamlDocument, text: bytes | None = None) -> Motion:
    """Resolve a validated keyframe file; `document` locates problems."""
    reference = _robot_reference(spec.robot, document.path)
    if reference is None:
        known = resources.known_robots()
        raise InputError(
            [
                document.problem(
                    ("robot",),
                    f"no robot '{spec.robot}'{did_you_mean(spec.robot, known)}; known: {', '.join(known)}",
                )
            ]
        )
    robot = _robot(reference)
    problems: list[Problem] = []
    keyframes: list[Keyframe] = []
    q = np.zeros(robot.nq)
    rpy = np.zeros(3)
    contacts: tuple[str, ...] = ()
    time_s = 0.0
    allowed_contacts = contact_links(robot)
    for index, frame in enumerate(spec.keyframes):
        where = ("keyframes", index)
        if index == 0 and frame.duration_s is not None:
            problems.append(
                document.problem((*where, "duration_s"), "the first keyframe is the start: no duration")
            )
        if index > 0 and frame.duration_s is None:
            problems.append(
                document.problem(
                    where, "duration_s: expected the time from the previous keyframe [s], found none"
                )
            )
        time_s += frame.duration_s or 0.0
        q = q.copy()
        for key, angle in frame.joints_deg.items():
            if key not in robot.joint_names:
                problems.append(
                    document.problem(
                        (*where, "joints_deg", key),
                        f"no joint '{key}' in {robot.name}{did_you_mean(key, robot.joint_names)}",
                    )
                )
                continue
            q[robot.joint_index(key)] = np.radians(angle)
        for key, angle in frame.symmetric_deg.items():
            pair = (f"left_{key}", f"right_{key}")
            if not all(name in robot.joint_names for name in pair):
                problems.append(
                    document.problem(
                        (*where, "symmetric_deg", key),
                        f"expected a joint X with left_X and right_X in {robot.name}, found no {' or '.join(pair)}",
                    )
                )
                continue
            for name in pair:
                q[robot.joint_index(name)] = np.radians(angle)
        low, high = np.degrees(robot.limits.lower_rad), np.degrees(robot.limits.upper_rad)
        for j in np.flatnonzero(
            (np.degrees(q) < low - LIMIT_SLACK_DEG) | (np.degrees(q) > high + LIMIT_SLACK_DEG)
        ):
            name = robot.joint_names[j]
            located: tuple[str, str] = (
                ("joints_deg", name) if name in frame.joints_deg else ("symmetric_deg", name.split("_", 1)[1])
            )
            problems.append(
                document.problem(
                    (*where, *located),
                    f"{name}: expected an angle within [{low[j]:.1f}, {high[j]:.1f}] deg, found {np.degrees(q[j]):.1f}",
                )
            )
        if frame.torso_rpy_deg is not None:
            rpy = np.radians(np.array(frame.torso_rpy_deg, dtype=float))
        if frame.contacts is not None:
            for k, link in enumerate(frame.contacts):
                if link not in allowed_contacts:
                    problems.append(
                        document.problem(
                            (*where, "contacts", k),
                            f"expected a link with collision shapes or a foot ({', '.join(allowed_contacts)}), found '{link}'",
                        )
                    )
            contacts = tuple(frame.contacts)
        if index == 0 and (frame.torso_rpy_deg is None or not frame.contacts):
            problems.append(
                document.problem(
                    where, "the first keyframe needs torso_rpy_deg and contacts (how the robot lies)"
                )
            )
        keyframes.append(
            Keyframe(
                frame.name or f"keyframe {index}",
                time_s,
                frame.duration_s or 0.0,
                q,
                rpy,
                contacts,
                frame.tips,
            )
        )
    if problems:
        raise InputError(problems)
    return Motion(
        name=spec.name or document.path.name.removesuffix(".yaml"),
        robot_name=reference,
        source=document.path,
        description=spec.description,
        starts_from=spec.starts_from,
        friction_coefficient=spec.friction_coefficient or robot.ground_friction_coefficient,
        keyframes=tuple(keyframes),
        source_sha256=hashlib.sha256(document.path.read_bytes() if text is None else text).hexdigest(),
        dynamics=spec.dynamics,
    )
