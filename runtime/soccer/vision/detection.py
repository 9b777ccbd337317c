"""Features in a segmented image: the ball, goal posts and white line points (TULip paper, §4).

- Ball: the largest orange connected component. Its pixels, filled row by row (a highlight must
  not make a hole), see a solid angle Ω; the ball is a sphere of radius R, so its silhouette is a
  cone of half-angle α with Ω = 2π (1 − cos α), the ball's centre lies along the cone's axis (the
  solid-angle-weighted mean of the pixel rays) at distance d = R / sin α from the camera. (The
  tangent point lies at R / tan α: the small-angle form d ≈ (D/2) / tan α is within 2.5 % of it
  from 0.5 m on.) Measuring Ω rather than a pixel diameter uses every pixel of the blob and is
  right off the optical axis, where a sphere's image is an ellipse.
- Goal posts: connected blobs of a goal colour without their rows that are much wider than the
  blob's typical row (the crossbar); what stays connected and is much taller than wide is a post,
  slanted or not, and its lowest pixel is the post's foot on the ground.
- Line points: along every `line_scan_step_px`-th column and row, runs of white with green on both
  sides whose width on the ground is that of a line; their middle, projected to the ground.

Frames: camera frame C (x forward, y left, z up), world frame W; pixels (u, v) with integer
centres (`runtime.soccer.vision.camera`). Lengths [m], angles [rad], solid angles [sr].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import numpy as np
from pydantic import Field, StrictInt

from runtime.config import PositiveReal, StrictModel
from runtime.soccer.vision.camera import CameraModel, CameraPose, bearing_elevation_rad
from runtime.soccer.vision.segmentation import Colour, ColourTable

PositiveInt = Annotated[StrictInt, Field(gt=0)]


class DetectionParameters(StrictModel):
    """Tuning of the feature detectors (from `vision.yaml`)."""

    ball_min_pixels: PositiveInt = Field(
        default=6, description="Smallest orange blob taken for the ball [px]."
    )
    post_min_height_px: PositiveInt = Field(default=8, description="Shortest post (visible rows) [px].")
    post_max_width_factor: PositiveReal = Field(
        default=2.5, description="Rows wider than this × the typical row of their blob are the crossbar."
    )
    post_min_width_px: PositiveInt = Field(default=2, description="Narrowest post [px].")
    post_min_aspect: PositiveReal = Field(default=2.0, description="Least visible height / width of a post.")
    line_scan_step_px: PositiveInt = Field(default=4, description="Scan every n-th column and row for lines.")
    line_edge_tolerance_px: PositiveInt = Field(
        default=2, description="Green must follow a white run within this many pixels on both sides."
    )
    line_max_width_factor: PositiveReal = Field(
        default=3.0, description="Widest white run taken for a line, in line widths on the ground."
    )


@dataclass(frozen=True)
class FeatureSizes:
    """Known sizes of the things the detectors look for [m] (from the field description)."""

    ball_diameter_m: float
    line_width_m: float
    goal_post_diameter_m: float


@dataclass(frozen=True)
class BallDetection:
    """The ball as one camera sees it.

    Attributes:
        centroid_px: mean (u, v) of the filled blob [px].
        pixel_count: pixels of the filled blob.
        solid_angle_sr: solid angle of the blob [sr].
        angular_radius_rad: half-angle α of the ball's silhouette cone [rad].
        direction_in_camera: unit vector from the camera to the ball's centre, in C.
        bearing_rad, elevation_rad: angles of that direction in C [rad].
        distance_m: camera to ball centre from the apparent size, R / sin α [m].
        position_in_world_m: camera position + distance × direction, in W [m].
        position_on_ground_m: the direction met with the plane z = R (the ball on the floor), in W [m].
        touches_border: the blob reaches the image border: direction and size then come from a cone
            fitted to the outline off the border, not from the (cut) solid angle.
    """

    centroid_px: np.ndarray
    pixel_count: int
    solid_angle_sr: float
    angular_radius_rad: float
    direction_in_camera: np.ndarray
    bearing_rad: float
    elevation_rad: float
    distance_m: float
    position_in_world_m: np.ndarray
    position_on_ground_m: np.ndarray
    touches_border: bool


@dataclass(frozen=True)
class GoalPost:
    """A vertical goal-coloured post.

    Attributes:
        colour: `Colour.YELLOW` or `Colour.BLUE`.
        column_px: image column of the post's middle [px].
        width_px, height_px: visible width and height [px].
        foot_row_px: image row of the post's lowest pixel [px].
        bearing_rad: bearing of the post's foot in C [rad].
        foot_visible: the foot is inside the image (not cut by its bottom edge).
        cut_at_side: the post touches the left or right image edge.
        position_on_ground_m: the post's axis on the ground in W [m] (NaN if the foot is not seen).
    """

    colour: Colour
    column_px: float
    width_px: int
    height_px: int
    foot_row_px: int
    bearing_rad: float
    foot_visible: bool
    cut_at_side: bool
    position_on_ground_m: np.ndarray


@dataclass(frozen=True)
class LinePoints:
    """Points on white field lines: pixels (N, 2) as (u, v), rays (N, 3) in C, ground points (N, 3) in W."""

    pixels_px: np.ndarray
    rays_in_camera: np.ndarray
    points_on_ground_m: np.ndarray

    def __len__(self) -> int:
        return len(self.pixels_px)


@dataclass(frozen=True)
class Detections:
    """Everything found in one frame."""

    labels: np.ndarray
    ball: BallDetection | None
    posts: list[GoalPost]
    line_points: LinePoints


@dataclass(frozen=True)
class Runs:
    """Horizontal runs of one colour class in a label image, row-major: run k covers the pixels
    `rows[k], starts[k] … ends[k]` (inclusive); all runs of the image, or a selection of them."""

    rows: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    colours: np.ndarray

    @classmethod
    def of_labels(cls, labels: np.ndarray) -> Runs:
        """Run-length encoding of every row of a label image (H, W)."""
        height, width = labels.shape
        change_rows, change_columns = np.nonzero(labels[:, 1:] != labels[:, :-1])
        keys = np.concatenate([np.arange(height) * width, change_rows * width + change_columns + 1])
        keys.sort()
        rows, starts = np.divmod(keys, width)
        ends = np.full(len(keys), width - 1)
        same_row = rows[1:] == rows[:-1]
        ends[:-1][same_row] = starts[1:][same_row] - 1
        return cls(rows, starts, ends, labels[rows, starts])

    @classmethod
    def of_mask(cls, mask: np.ndarray) -> Runs:
        """The runs of True in a boolean image (colour 1)."""
        runs = cls.of_labels(mask.astype(np.uint8))
        return runs.select(1)

    def select(self, colour: int) -> Runs:
        """The runs of one colour."""
        chosen = self.colours == colour
        return Runs(self.rows[chosen], self.starts[chosen], self.ends[chosen], self.colours[chosen])

    def take(self, indices: np.ndarray) -> Runs:
        """The runs at `indices` (ascending, to stay row-major)."""
        return Runs(self.rows[indices], self.starts[indices], self.ends[indices], self.colours[indices])

    @property
    def lengths(self) -> np.ndarray:
        """Pixels of every run."""
        lengths: np.ndarray = self.ends - self.starts + 1
        return lengths

    def __len__(self) -> int:
        return len(self.rows)


def connected_components(runs: Runs, min_pixels: int = 1) -> list[np.ndarray]:
    """Group runs into 8-connected components of at least `min_pixels` pixels.

    Returns the run indices (ascending) of each component, largest pixel count first. Vectorized:
    the runs of the next row that touch a run form a contiguous range found by binary search;
    union by hooking roots onto smaller roots, then pointer jumping, until no edge joins two roots.
    """
    count = len(runs)
    if count == 0:
        return []
    rows, starts, ends = runs.rows, runs.starts, runs.ends
    key = int(ends.max()) + 3  # row-major keys row · key + column, with room for column − 1 and + 1
    start_keys, end_keys = rows * key + starts, rows * key + ends
    first = np.searchsorted(end_keys, (rows + 1) * key + starts - 1, side="left")
    beyond = np.searchsorted(start_keys, (rows + 1) * key + ends + 1, side="right")
    touching = np.maximum(beyond - first, 0)
    a = np.repeat(np.arange(count), touching)
    offsets = np.arange(len(a)) - np.repeat(np.cumsum(touching) - touching, touching)
    b = np.repeat(first, touching) + offsets
    parent = np.arange(count)
    while len(a):
        root_a, root_b = parent[a], parent[b]
        apart = root_a != root_b
        if not apart.any():
            break
        a, b, root_a, root_b = a[apart], b[apart], root_a[apart], root_b[apart]
        parent[np.maximum(root_a, root_b)] = np.minimum(root_a, root_b)  # any smaller root will do
        while True:
            jumped = parent[parent]
            if np.array_equal(jumped, parent):
                break
            parent = jumped
    order = np.argsort(parent, kind="stable")  # stable: each component stays row-major
    boundaries = np.concatenate([[0], np.flatnonzero(np.diff(parent[order])) + 1])
    groups = np.split(order, boundaries[1:])
    sizes = np.add.reduceat(runs.lengths[order], boundaries)
    ranked = np.argsort(-sizes, kind="stable")
    return [groups[i] for i in ranked if sizes[i] >= min_pixels]


def detect_ball(
    runs: Runs,
    camera: CameraModel,
    pose: CameraPose,
    ball_diameter_m: float,
    min_pixels: int,
) -> BallDetection | None:
    """The largest orange component of the label runs, or None if none has `min_pixels` or more."""
    orange = runs.select(Colour.BALL)
    components = connected_components(orange, min_pixels)
    if not components:
        return None
    blob = orange.take(components[0])
    span_rows, first = np.unique(blob.rows, return_index=True)  # row-major: sorted by row
    span_starts = np.minimum.reduceat(blob.starts, first)
    span_ends = np.maximum.reduceat(blob.ends, first)
    widths = span_ends - span_starts + 1
    pixel_count = int(widths.sum())
    omega_sum, weighted_sum = camera.row_prefix_sums
    solid_angle = float(np.sum(omega_sum[span_rows, span_ends + 1] - omega_sum[span_rows, span_starts]))
    axis = np.sum(weighted_sum[span_rows, span_ends + 1] - weighted_sum[span_rows, span_starts], axis=0)
    direction = axis / np.linalg.norm(axis)
    cos_alpha = float(np.clip(1.0 - solid_angle / (2.0 * np.pi), -1.0, 1.0))
    touches = bool(
        span_rows[0] == 0
        or span_rows[-1] == camera.height - 1
        or span_starts.min() == 0
        or span_ends.max() == camera.width - 1
    )
    if touches:  # the solid angle and its centroid are of the visible part only: fit the outline
        fitted = _fit_silhouette_cone(camera, span_rows, span_starts, span_ends)
        if fitted is not None:
            direction, cos_alpha = fitted
    alpha = float(np.arccos(cos_alpha))
    radius = ball_diameter_m / 2.0
    distance = radius / np.sin(alpha)
    bearing, elevation = bearing_elevation_rad(direction)
    centre_u = float(np.sum(widths * (span_starts + span_ends) / 2.0) / pixel_count)
    centre_v = float(np.sum(widths * span_rows) / pixel_count)
    return BallDetection(
        centroid_px=np.array([centre_u, centre_v]),
        pixel_count=pixel_count,
        solid_angle_sr=solid_angle,
        angular_radius_rad=alpha,
        direction_in_camera=direction,
        bearing_rad=float(bearing),
        elevation_rad=float(elevation),
        distance_m=float(distance),
        position_in_world_m=pose.position_m + distance * pose.rays_to_world(direction),
        position_on_ground_m=pose.intersect_plane(direction, radius),
        touches_border=touches,
    )


SILHOUETTE_MIN_POINTS = 12
"""Outline points (span ends off the image border) a cut ball needs for the cone fit."""


def _fit_silhouette_cone(
    camera: CameraModel, rows: np.ndarray, starts: np.ndarray, ends: np.ndarray
) -> tuple[np.ndarray, float] | None:
    """Axis (unit, in C) and cos of the half-angle of the cone of rays that grazes a sphere, fitted to
    the outline of a blob the image border cuts: the pixel edges left of each span's start and right
    of its end, where those are not the image border. Every grazing ray r satisfies r · c = cos α, so
    x = c / cos α solves r · x = 1 (linear least squares). None when too few points or no cone fits."""
    left, right = starts > 0, ends < camera.width - 1
    u = np.concatenate([starts[left] - 0.5, ends[right] + 0.5])
    v = np.concatenate([rows[left], rows[right]]).astype(float)
    if len(u) < SILHOUETTE_MIN_POINTS:
        return None
    rays = camera.pixels_to_rays(np.column_stack([u, v]))
    x, *_ = np.linalg.lstsq(rays, np.ones(len(rays)), rcond=None)
    norm = float(np.linalg.norm(x))
    if not norm > 1.0:  # cos α = 1 / |x| must lie in (0, 1)
        return None
    return x / norm, 1.0 / norm


def detect_goal_posts(
    runs: Runs,
    camera: CameraModel,
    pose: CameraPose,
    colour: Colour,
    post_diameter_m: float,
    parameters: DetectionParameters,
) -> list[GoalPost]:
    """Vertical posts of one goal colour, largest first.

    Each connected component of the colour loses its rows that are much wider than the component's
    typical row (the crossbar); what stays connected and is much taller than wide is a post."""
    coloured = runs.select(colour)
    widths = coloured.lengths
    height, width = camera.height, camera.width
    smallest = parameters.post_min_height_px * parameters.post_min_width_px
    narrow = [
        component[widths[component] <= parameters.post_max_width_factor * np.median(widths[component])]
        for component in connected_components(coloured, smallest)
    ]
    if not narrow:
        return []
    candidates = coloured.take(np.sort(np.concatenate(narrow)))
    posts = []
    for piece in connected_components(candidates, smallest):
        post = candidates.take(piece)
        rows, starts, ends = post.rows, post.starts, post.ends
        top, bottom = int(rows[0]), int(rows[-1])
        post_height = bottom - top + 1
        post_width = int(np.median(post.lengths))
        if (
            post_height < parameters.post_min_height_px
            or post_width < parameters.post_min_width_px
            or post_height < parameters.post_min_aspect * post_width
        ):
            continue
        foot = rows == bottom
        column = (float(starts[foot].min()) + float(ends[foot].max())) / 2.0
        foot_ray = camera.pixels_to_rays(np.array([column, bottom + 0.5]))  # the lowest pixel's lower edge
        foot_visible = bottom < height - 1
        horizontal = pose.rays_to_world(foot_ray) * np.array([1.0, 1.0, 0.0])
        axis = pose.intersect_plane(foot_ray, 0.0) + post_diameter_m / 2.0 * horizontal / np.linalg.norm(
            horizontal
        )
        posts.append(
            GoalPost(
                colour=colour,
                column_px=column,
                width_px=post_width,
                height_px=post_height,
                foot_row_px=bottom,
                bearing_rad=float(bearing_elevation_rad(foot_ray)[0]),
                foot_visible=foot_visible,
                cut_at_side=bool(starts.min() == 0 or ends.max() == width - 1),
                position_on_ground_m=axis if foot_visible else np.full(3, np.nan),
            )
        )
    return posts


_LINE, _FIELD = int(Colour.LINE), int(Colour.FIELD)


def _line_runs(scan_lines: np.ndarray, tolerance: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """White runs with green within `tolerance` pixels before and after, along each row of
    `scan_lines` (n, L), a C-contiguous stack of sampled image rows or columns.

    Returns (index of the scan line, first pixel, last pixel) of each run."""
    count, length = scan_lines.shape
    padded = np.zeros((count, length + 2), dtype=np.int8)
    padded[:, 1:-1] = scan_lines == _LINE
    which, edges = np.nonzero(np.diff(padded, axis=1))  # per scan line: start, end, start, end, …
    which, first, last = which[0::2], edges[0::2], edges[1::2] - 1
    green = np.zeros((count, length + 2 * tolerance), dtype=bool)  # padded so probes never leave it
    green[:, tolerance : tolerance + length] = scan_lines == _FIELD
    before = np.zeros(len(first), dtype=bool)
    behind = np.zeros(len(first), dtype=bool)
    for k in range(1, tolerance + 1):
        before |= green[which, tolerance + first - k]
        behind |= green[which, tolerance + last + k]
    keep = before & behind
    return which[keep], first[keep], last[keep]


def detect_line_points(
    labels: np.ndarray,
    camera: CameraModel,
    pose: CameraPose,
    line_width_m: float,
    parameters: DetectionParameters,
) -> LinePoints:
    """Points on field lines, scanning columns and rows; see the module docstring."""
    step, tolerance = parameters.line_scan_step_px, parameters.line_edge_tolerance_px
    columns = np.arange(0, labels.shape[1], step)
    rows = np.arange(0, labels.shape[0], step)
    column_index, first_rows, last_rows = _line_runs(np.ascontiguousarray(labels[:, columns].T), tolerance)
    row_index, first_columns, last_columns = _line_runs(labels[rows], tolerance)
    u_of_columns, v_of_rows = columns[column_index], rows[row_index]
    # (u, v) of the run's middle, and of its two outer edges, for column runs then row runs
    u = np.concatenate([u_of_columns, (first_columns + last_columns) / 2.0])
    v = np.concatenate([(first_rows + last_rows) / 2.0, v_of_rows])
    u_near = np.concatenate([u_of_columns, first_columns - 0.5])
    v_near = np.concatenate([first_rows - 0.5, v_of_rows])
    u_far = np.concatenate([u_of_columns, last_columns + 0.5])
    v_far = np.concatenate([last_rows + 0.5, v_of_rows])
    edges = camera.pixels_to_rays(
        np.stack([np.concatenate([u_near, u_far]), np.concatenate([v_near, v_far])], axis=-1)
    )
    on_ground = pose.intersect_plane(edges, 0.0)
    half = len(u)
    ground_width = np.linalg.norm(on_ground[:half] - on_ground[half:], axis=-1)
    keep = ground_width <= parameters.line_max_width_factor * line_width_m  # NaN (sky) compares False
    centres = np.stack([u[keep], v[keep]], axis=-1)
    rays = camera.pixels_to_rays(centres)
    return LinePoints(
        pixels_px=centres, rays_in_camera=rays, points_on_ground_m=pose.intersect_plane(rays, 0.0)
    )


class Detector:
    """Segmentation and every detector for frames of one camera."""

    def __init__(
        self,
        camera: CameraModel,
        table: ColourTable,
        parameters: DetectionParameters,
        sizes: FeatureSizes,
    ):
        self.camera = camera
        self.table = table
        self.parameters = parameters
        self.sizes = sizes
        _ = camera.row_prefix_sums  # build the per-pixel maps now, not in the first frame

    def _labels(self, image_rgb: np.ndarray) -> np.ndarray:
        """The colour classes of an 8-bit RGB frame (H, W, 3) of this camera's size."""
        size = (self.camera.height, self.camera.width)
        if np.shape(image_rgb)[:2] != size:
            raise ValueError(f"expected a {size[0]} x {size[1]} frame, found {np.shape(image_rgb)}")
        return self.table.classify(image_rgb)

    def detect_ball(self, image_rgb: np.ndarray, pose: CameraPose) -> BallDetection | None:
        """Only the ball in a frame taken from `pose` (the second camera of a stereo pair)."""
        runs = Runs.of_labels(self._labels(image_rgb))
        return detect_ball(
            runs, self.camera, pose, self.sizes.ball_diameter_m, self.parameters.ball_min_pixels
        )

    def detect(self, image_rgb: np.ndarray, pose: CameraPose) -> Detections:
        """Segment an 8-bit RGB frame (H, W, 3) taken from `pose` and find ball, posts and lines."""
        labels = self._labels(image_rgb)
        runs = Runs.of_labels(labels)
        parameters = self.parameters
        posts = [
            post
            for colour in (Colour.YELLOW, Colour.BLUE)
            for post in detect_goal_posts(
                runs, self.camera, pose, colour, self.sizes.goal_post_diameter_m, parameters
            )
        ]
        return Detections(
            labels=labels,
            ball=detect_ball(runs, self.camera, pose, self.sizes.ball_diameter_m, parameters.ball_min_pixels),
            posts=posts,
            line_points=detect_line_points(labels, self.camera, pose, self.sizes.line_width_m, parameters),
        )
