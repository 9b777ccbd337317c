"""`gaitlab getup-search` (gaitlab/getup_search.py): the templates' parameters land in the keyframe file
they generate, segments are lengthened to the joints' speed limits (against the sampled eq. (2)
profile's peak speed), and the cross-entropy search minimises a closed-form cost."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from gaitlab.cli import main
from gaitlab.getup_search import SPEED_SHARE, Evaluation, cross_entropy, keyframe_yaml
from gaitlab.getup_templates import TEMPLATES, Template
from gaitlab.motion.load import load_motion
from gaitlab.motion.sample import sample_motion
from runtime.robot.model import load_robot


@pytest.mark.parametrize("name", sorted(TEMPLATES))
def test_parameters_land_in_the_file_and_speeds_stay_within_the_limits(name: str) -> None:
    template = TEMPLATES[name]
    robot = load_robot("tulip")
    rng = np.random.default_rng(3)
    for _ in range(3):
        x = template.clip(
            template.middle() + 2 * template.spread() * rng.standard_normal(len(template.middle()))
        )
        motion = load_motion(Path(f"{template.name}.yaml"), keyframe_yaml(template, x).encode())
        for parameter, value in zip(template.parameters, x, strict=True):
            frame = motion.keyframes[parameter.keyframe]
            if parameter.what == "duration_s":
                assert frame.duration_s >= round(value, 3) - 1e-9
            elif parameter.what == "torso_pitch":
                assert math.degrees(frame.rpy_torso_in_world_rad[1]) == pytest.approx(value, abs=0.06)
            else:
                one_side = parameter.what.startswith(("left_", "right_"))
                names = [parameter.what] if one_side else [f"{s}_{parameter.what}" for s in ("left", "right")]
                for name in names:
                    index = robot.joint_names.index(name)
                    assert math.degrees(frame.q_rad[index]) == pytest.approx(value, abs=0.006)
        samples = sample_motion(motion, 1.0 / robot.control_period_s)
        peak = np.max(np.abs(samples.qd_rad_s), axis=0)
        assert np.all(peak <= SPEED_SHARE * np.asarray(robot.limits.velocity_rad_s) * (1 + 1e-3))


def test_cross_entropy_finds_the_minimum_of_a_quadratic() -> None:
    template = TEMPLATES["face_up"]
    target = template.clip(template.middle() + 0.7 * template.spread())
    scale = template.spread()

    def cost(x: np.ndarray) -> Evaluation:
        value = float(np.sum(((x - target) / scale) ** 2))
        return Evaluation(value, 0, 1, math.nan, 0.0, "")

    start = cost(template.middle()).cost
    _, best = cross_entropy(template, cost, 30, 32, 8, np.random.default_rng(0), lambda *_: None)
    assert best.cost < 0.05 * start


def test_template_ranges_are_within_the_joint_limits() -> None:
    robot = load_robot("tulip")
    for template in TEMPLATES.values():
        assert isinstance(template, Template)
        for parameter in template.parameters:
            if parameter.what in ("duration_s", "torso_pitch"):
                continue
            one_side = parameter.what.startswith(("left_", "right_"))
            index = robot.joint_names.index(parameter.what if one_side else f"left_{parameter.what}")
            assert math.radians(parameter.low) >= robot.limits.lower_rad[index]
            assert math.radians(parameter.high) <= robot.limits.upper_rad[index]


@pytest.mark.parametrize(
    "arguments",
    [["--poses", "1,a"], ["--elite", "9", "--population", "8"], ["--rounds", "0"], ["--time-limit", "-1"]],
)
def test_bad_arguments_exit_2_without_output(tmp_path: Path, arguments: list[str]) -> None:
    out = tmp_path / "motion.yaml"
    assert main(["getup-search", "--out", str(out), *arguments]) == 2
    assert not out.exists()
