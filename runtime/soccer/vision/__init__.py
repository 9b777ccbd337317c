"""Vision (TULip paper, §4): segment by colour, detect features, inverse lens model to 2-D angles.

`robots/<robot>/vision.yaml` holds the camera intrinsics, the colour thresholds and the detector
tuning (`VisionConfig`); `load_vision_config` reads it strictly, `build_detector` turns it into a
`Detector` whose `detect(image_rgb, camera_pose)` finds ball, goal posts and line points.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from runtime import resources
from runtime.config import StrictModel, load_yaml, validate
from runtime.soccer.vision.camera import (
    CameraIntrinsics,
    CameraModel,
    CameraPose,
    bearing_elevation_rad,
    camera_pose_from_joints,
)
from runtime.soccer.vision.detection import (
    BallDetection,
    DetectionParameters,
    Detections,
    Detector,
    FeatureSizes,
    GoalPost,
    LinePoints,
    detect_ball,
    detect_goal_posts,
    detect_line_points,
)
from runtime.soccer.vision.segmentation import (
    Colour,
    ColourTable,
    ColourThresholds,
    HsvRange,
    calibrate_thresholds,
    rgb_to_hsv,
)
from runtime.soccer.vision.stereo import StereoBall, stereo_agrees, stereo_ball, triangulate

__all__ = [
    "BallDetection",
    "CameraIntrinsics",
    "CameraModel",
    "CameraPose",
    "Colour",
    "ColourTable",
    "ColourThresholds",
    "DetectionParameters",
    "Detections",
    "Detector",
    "FeatureSizes",
    "GoalPost",
    "HsvRange",
    "LinePoints",
    "StereoBall",
    "VisionConfig",
    "bearing_elevation_rad",
    "build_detector",
    "calibrate_thresholds",
    "camera_pose_from_joints",
    "detect_ball",
    "detect_goal_posts",
    "detect_line_points",
    "load_vision_config",
    "rgb_to_hsv",
    "stereo_agrees",
    "stereo_ball",
    "triangulate",
]


class VisionConfig(StrictModel):
    """The schema of `vision.yaml`."""

    camera_frames: list[str] = Field(
        min_length=1, description="URDF frames of the cameras that share these intrinsics."
    )
    camera: CameraIntrinsics
    colours: ColourThresholds
    detection: DetectionParameters = Field(default_factory=DetectionParameters)


def load_vision_config(robot_or_path: str | Path) -> VisionConfig:
    """Read `robots/<robot>/vision.yaml` (or a given file). Raises `InputError` with file and line."""
    candidate = Path(robot_or_path)
    if candidate.suffix in (".yaml", ".yml"):
        return validate(VisionConfig, load_yaml(candidate))
    folder = candidate if candidate.is_dir() else resources.find("robots", str(robot_or_path))
    return validate(VisionConfig, load_yaml((folder or candidate) / "vision.yaml"))


def build_detector(config: VisionConfig, sizes: FeatureSizes) -> Detector:
    """A `Detector` with the camera model and colour table of `config`."""
    return Detector(
        CameraModel(config.camera), ColourTable.from_thresholds(config.colours), config.detection, sizes
    )
