"""Load a phase file: validate it, compose its phases, resolve postures, and refuse what cannot walk.

Refused with a located `InputError` (file:line:column: field: message): schema faults (see
`runtime.config`), an unknown robot, a walk and a kick in one file, an override naming no phase, a
double-support phase that moves the other foot or lifts it, a stance foot in the air, a swing foot
below the ground, feet interpenetrating, and a posture a leg cannot reach.
"""

from __future__ import annotations

import hashlib
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from gaitlab.model.per_robot import per_robot
from gaitlab.model.support_polygon import separating_gap_m
from gaitlab.phases.compose import Draft, compose_kick, compose_walk
from gaitlab.phases.gait import Gait, Phase
from gaitlab.phases.posture import COM, SWING, SWING_RPY, TORSO_RPY, Posture
from gaitlab.phases.reach import SLACK_M, LegReach
from gaitlab.phases.schema import DynamicSettings, IkGains, Override, PhaseFile, PostureFields, Stability
from gaitlab.phases.standing import standing_posture, standing_width_m
from gaitlab.phases.trajectory import phase_start_times_s, sample, stance_poses_in_world
from runtime import resources
from runtime.config import YamlDocument, load_yaml, validate
from runtime.errors import InputError, Problem, did_you_mean
from runtime.robot.model import Robot, load_robot
from runtime.robot.side import Side

GROUND_TOLERANCE_M = 1e-6
"""A foot within this of z = 0 is on the ground [m]."""
FLAT_TOLERANCE_RAD = 1e-6
MAX_GAIT_S = 3600.0
"""Longest gait accepted [s]; longer ones are refused before any sampling (memory grows with duration)."""
DYNAMIC_IK_GAINS = IkGains(position_per_s=200.0, orientation_per_s=200.0)
"""CLIK gains of a dynamic gait unless its file sets them: at the default 50/s its fast swings leave
0.11 mm of CLIK error, more than the 0.1 mm `gaitlab check` allows (200/s: 0.03 mm)."""
CHECK_RATE_HZ = 100.0
"""Sampling rate of the load-time geometric checks [Hz]."""


@lru_cache(maxsize=8)
def _robot(name: str) -> Robot:
    return load_robot(name)


def _apply(draft: Draft, fields: PostureFields, origin: tuple[str | int, ...]) -> Draft:
    """Draft with the posture fields of an override or explicit phase (degrees → radians)."""
    updates: dict[str, object] = {"origin": origin}
    if fields.com_in_stance_m is not None:
        updates["com_in_stance_m"] = np.array(fields.com_in_stance_m)
    if fields.torso_rpy_deg is not None:
        updates["torso_rpy_rad"] = np.radians(fields.torso_rpy_deg)
    if fields.swing_in_stance_m is not None:
        updates["swing_in_stance_m"] = np.array(fields.swing_in_stance_m)
    if fields.swing_rpy_deg is not None:
        updates["swing_rpy_rad"] = np.radians(fields.swing_rpy_deg)
    return replace(draft, **updates)  # type: ignore[arg-type]


def _override(drafts: list[Draft], index: int, override: Override, document: YamlDocument) -> None:
    names = [draft.name for draft in drafts]
    where = ("overrides", index, "phase")
    if isinstance(override.phase, int):
        if not 0 <= override.phase < len(drafts):
            raise InputError(
                [
                    document.problem(
                        where, f"no phase {override.phase}: the gait has phases 0..{len(drafts) - 1}"
                    )
                ]
            )
        position = override.phase
    elif override.phase in names:
        position = names.index(override.phase)
    else:
        raise InputError(
            [
                document.problem(
                    where, f"no phase named '{override.phase}'{did_you_mean(override.phase, names)}"
                )
            ]
        )
    draft = _apply(drafts[position], override, ("overrides", index))
    if override.duration_s is not None:
        draft = replace(draft, duration_s=override.duration_s)
    drafts[position] = draft


def _resolve(drafts: list[Draft], standing_right: Posture) -> list[Phase]:
    """Chain the drafts: each starts where the previous ended, re-expressed at a stance change."""
    phases: list[Phase] = []
    previous_stance = drafts[0].stance
    current = standing_right.expressed_for(previous_stance, Side.RIGHT)
    for draft in drafts:
        if draft.stance is not previous_stance:
            current = current.with_stance_swapped()
        vector = current.vector.copy()
        for part, value in (
            (COM, draft.com_in_stance_m),
            (TORSO_RPY, draft.torso_rpy_rad),
            (SWING, draft.swing_in_stance_m),
            (SWING_RPY, draft.swing_rpy_rad),
        ):
            if value is not None:
                vector[part] = value
        end = Posture(vector)
        phases.append(
            Phase(draft.name, draft.kind, draft.stance, draft.duration_s, current, end, draft.origin)
        )
        current, previous_stance = end, draft.stance
    return phases


def _mirrored(phase: Phase) -> Phase:
    return replace(phase, stance=phase.stance.other, start=phase.start.mirrored(), end=phase.end.mirrored())


def phase_label(index: int, phase: Phase) -> str:
    """How problems name a phase: index, name, kind and stance."""
    return f"phase {index} '{phase.name}' ({phase.kind.value}, stance {phase.stance.value})"


def _on_ground(posture: Posture) -> bool:
    rpy = posture.rpy_swing_in_stance_rad
    return abs(posture.position_swing_in_stance_m[2]) < GROUND_TOLERANCE_M and bool(
        np.all(np.abs(rpy[:2]) < FLAT_TOLERANCE_RAD)
    )


def _foot_state(posture: Posture) -> str:
    """Why the swing foot of `posture` is not flat on the ground: in the air [m] and/or tilted [deg]."""
    height = posture.position_swing_in_stance_m[2]
    roll, pitch = np.degrees(posture.rpy_swing_in_stance_rad[:2])
    parts = []
    if abs(height) >= GROUND_TOLERANCE_M:
        parts.append(
            f"in the air at z = {height:.4f} m" if height > 0 else f"below the ground at z = {height:.4f} m"
        )
    if max(abs(roll), abs(pitch)) >= np.degrees(FLAT_TOLERANCE_RAD):
        parts.append(f"tilted by roll {roll:.1f} deg, pitch {pitch:.1f} deg")
    return " and ".join(parts)


def _phase_problems(gait: Gait, document: YamlDocument) -> list[Problem]:
    problems = []
    for i, phase in enumerate(gait.phases):
        previous = gait.phases[i - 1] if i else None
        if previous is not None and phase.stance is not previous.stance and not _on_ground(previous.end):
            problems.append(
                document.problem(
                    phase.origin,
                    f"{phase_label(i, phase)}: the new stance foot ({phase.stance.value}) is {_foot_state(previous.end)} "
                    f"when phase {i - 1} ends; land it flat before standing on it",
                )
            )
            continue
        if not phase.kind.both_feet_down:
            continue
        moved = not np.allclose(phase.start.vector[3:6], phase.end.vector[3:6], atol=1e-9) or not np.allclose(
            phase.start.vector[9:12], phase.end.vector[9:12], atol=1e-9
        )
        if moved:
            problems.append(
                document.problem(
                    phase.origin,
                    f"{phase_label(i, phase)}: both feet are on the ground, so the other foot must not move",
                )
            )
        elif not _on_ground(phase.end):
            problems.append(
                document.problem(
                    phase.origin,
                    f"{phase_label(i, phase)}: both feet must be flat on the ground, but the {phase.stance.other.value} foot "
                    f"is {_foot_state(phase.end)}",
                )
            )
    return problems


def _check_samples(gait: Gait) -> dict[str, np.ndarray]:
    """Samples for the geometric checks: the trajectory at CHECK_RATE_HZ plus every phase's end
    posture, so that no phase, however short, goes unchecked."""
    trajectory = sample(gait, CHECK_RATE_HZ)
    stance_poses = np.stack(stance_poses_in_world(gait.phases))
    ends = np.stack([phase.end.vector for phase in gait.phases])
    end_swing = np.stack([phase.end.transform_swing_to_stance() for phase in gait.phases])
    end_left = np.array([phase.stance is Side.LEFT for phase in gait.phases])
    swing_to_world = stance_poses @ end_swing
    left = np.where(end_left[:, None, None], stance_poses, swing_to_world)
    right = np.where(end_left[:, None, None], swing_to_world, stance_poses)
    return {
        "time_s": np.r_[trajectory.time_s, phase_start_times_s(gait) + [p.duration_s for p in gait.phases]],
        "phase_index": np.r_[trajectory.phase_index, np.arange(len(gait.phases))],
        "stance_is_left": np.r_[trajectory.stance_is_left, end_left],
        "task": np.vstack([trajectory.task, ends]),
        "left": np.concatenate([trajectory.transform_left_sole_to_world, left]),
        "right": np.concatenate([trajectory.transform_right_sole_to_world, right]),
    }


def _trajectory_problems(gait: Gait, robot: Robot, document: YamlDocument) -> list[Problem]:
    samples = _check_samples(gait)
    problems: list[Problem] = []

    def report(bad: np.ndarray, severity: np.ndarray, message: str) -> None:
        """One problem per phase with a bad sample, at its worst sample; `message` formats `{value}`."""
        for phase_index in np.unique(samples["phase_index"][bad]):
            rows = np.flatnonzero(bad & (samples["phase_index"] == phase_index))
            k = rows[np.argmax(severity[rows])]
            phase = gait.phases[int(phase_index)]
            text = message.format(value=severity[k], k=k)
            problems.append(
                document.problem(
                    phase.origin,
                    f"{phase_label(int(phase_index), phase)} at t = {samples['time_s'][k]:.2f} s: {text}",
                )
            )

    corners: dict[Side, np.ndarray] = {}
    poses = {Side.LEFT: samples["left"], Side.RIGHT: samples["right"]}
    for side in Side:
        local = robot.contact_corners_in_sole_m(side)
        corners[side] = np.einsum("nij,cj->nci", poses[side][:, :3, :3], local) + poses[side][:, None, :3, 3]
        depth = -corners[side][:, :, 2].min(axis=1)
        report(
            depth > GROUND_TOLERANCE_M, depth, f"the {side.value} foot goes {{value:.4f}} m below the ground"
        )
    box_height = max(robot.collision_box_height_m(side) for side in Side)
    close = np.abs(poses[Side.LEFT][:, 2, 3] - poses[Side.RIGHT][:, 2, 3]) < box_height
    overlap = close & (separating_gap_m(corners[Side.LEFT][..., :2], corners[Side.RIGHT][..., :2]) < -1e-6)
    report(overlap, overlap.astype(float), "the feet interpenetrate")
    reach = per_robot(robot, LegReach.of)
    for stance in Side:
        rows = np.flatnonzero(samples["stance_is_left"] == (stance is Side.LEFT))
        if len(rows) == 0:
            continue
        lengths = reach.leg_lengths_m(samples["task"][rows], stance)
        for side in Side:
            length = np.full(len(samples["time_s"]), -np.inf)
            length[rows] = lengths[side]
            report(
                length > reach.reach_m[side] + SLACK_M,
                length,
                f"the {side.value} leg would have to be {{value:.3f}} m long from hip to ankle; "
                f"it reaches {reach.reach_m[side]:.3f} m (CoM too high or the feet too far apart)",
            )
    return problems


def load_gait(path: Path | str, text: bytes | None = None) -> Gait:
    """Read, compose, resolve and check a phase file (or its contents `text`, named `path`). Raises
    `InputError` with located problems."""
    path = Path(path)
    document = load_yaml(path, text)
    return gait_from_spec(validate(PhaseFile, document), document, text=text)


def _robot_reference(robot: str, phase_file: Path) -> str | None:
    """A robot name on the search path, or a robot folder (a path, relative to the phase file's folder)
    as an absolute path; None when neither exists."""
    if "/" in robot or robot.startswith("."):
        folder = (phase_file.parent / robot).resolve()
        return str(folder) if (folder / "robot.yaml").is_file() else None
    return robot if robot in resources.known_robots() else None


def gait_from_spec(
    spec: PhaseFile, document: YamlDocument, check: bool = True, text: bytes | None = None
) -> Gait:
    """Compose, resolve and (with `check`) refuse what cannot walk; `document` locates problems and
    `text` (default: the file at its path) is what the gait's source hash is of."""
    path = document.path
    if spec.walk is not None and spec.kick is not None:
        raise InputError([document.problem(("kick",), "a file composes a walk or a kick, not both")])
    if spec.walk is None and spec.kick is None and not spec.phases:
        raise InputError([document.problem((), "nothing to do: give `walk`, `kick` or `phases`")])
    if spec.overrides and spec.walk is None and spec.kick is None:
        raise InputError(
            [document.problem(("overrides",), "overrides change composed phases: give `walk` or `kick` too")]
        )
    reference = _robot_reference(spec.robot, path)
    if reference is None:
        known = resources.known_robots()
        raise InputError(
            [
                document.problem(
                    ("robot",),
                    f"no robot '{spec.robot}'{did_you_mean(spec.robot, known)}; known: {', '.join(known)} "
                    f"(searched {resources.describe_search_path('robots')}; a robot folder is given as a path)",
                )
            ]
        )
    robot = _robot(reference)
    dynamic = _dynamic_settings(spec, robot, document)
    standing_right = standing_posture(robot, Side.RIGHT)
    width = standing_width_m(robot)
    drafts: list[Draft] = []
    if spec.walk is not None:
        drafts = compose_walk(spec.walk, standing_right, width)
    elif spec.kick is not None:
        drafts = compose_kick(spec.kick, standing_right, width)
    for index, override in enumerate(spec.overrides):
        _override(drafts, index, override, document)
    for index, explicit in enumerate(spec.phases):
        name = explicit.name or f"{explicit.kind.value} {len(drafts)}"
        draft = Draft(name, explicit.kind, explicit.stance, explicit.duration_s, ("phases", index))
        drafts.append(_apply(draft, explicit, ("phases", index)))
    phases = _resolve(drafts, standing_right)
    if spec.mirror:
        phases = [_mirrored(phase) for phase in phases]
    gait = Gait(
        name=spec.name or path.stem,
        robot_name=reference,
        source=path,
        description=spec.description,
        phases=tuple(phases),
        required_static_margin_m=(
            robot.required_static_margin_m
            if spec.required_static_margin_m is None
            else spec.required_static_margin_m
        ),
        ik_gains=spec.ik_gains or (IkGains() if dynamic is None else DYNAMIC_IK_GAINS),
        source_sha256=hashlib.sha256(path.read_bytes() if text is None else text).hexdigest(),
        stability=spec.stability,
        dynamic=dynamic,
        max_torque_fraction=1.0 if spec.max_torque_fraction is None else spec.max_torque_fraction,
    )
    if gait.duration_s > MAX_GAIT_S:
        raise InputError(
            [
                document.problem(
                    gait.phases[0].origin,
                    f"the gait lasts {gait.duration_s:.0f} s; at most {MAX_GAIT_S:.0f} s is accepted",
                )
            ]
        )
    if check:
        problems = _phase_problems(gait, document)
        if problems:
            raise InputError(problems)
    if dynamic is not None:
        from gaitlab.dynamic.load import plan_gait

        gait = plan_gait(gait, robot, document)
    if not check:
        return gait
    problems = _trajectory_problems(gait, robot, document)
    if problems:
        raise InputError(problems)
    return gait


def _dynamic_settings(spec: PhaseFile, robot: Robot, document: YamlDocument) -> DynamicSettings | None:
    """The `dynamic:` block of a dynamic gait with its defaults filled in (None for a static gait)."""
    if spec.stability is Stability.STATIC:
        if spec.dynamic is not None:
            raise InputError([document.problem(("dynamic",), "planning settings need `stability: dynamic`")])
        return None
    if spec.max_torque_fraction is not None:
        raise InputError(
            [
                document.problem(
                    ("max_torque_fraction",),
                    "a dynamic gait's torque reserve is dynamic.max_torque_fraction",
                )
            ]
        )
    if spec.required_static_margin_m is not None:
        raise InputError(
            [
                document.problem(
                    ("required_static_margin_m",),
                    "a dynamic gait keeps a ZMP margin, not a static one: give dynamic.zmp_margin_m",
                )
            ]
        )
    settings = spec.dynamic or DynamicSettings()
    if settings.zmp_margin_m is None:
        settings = settings.model_copy(update={"zmp_margin_m": robot.required_static_margin_m})
    return settings


def gait_robot(gait: Gait) -> Robot:
    """The robot a loaded gait was resolved against."""
    return _robot(gait.robot_name)
