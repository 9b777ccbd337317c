"""Self-localization: a particle filter over the robot's planar pose on the field (TULip paper, §5).

Frames and units:
    field frame F   = the world frame of `runtime.soccer.field`: origin at the centre spot, x towards the goal
                      at +x, y to the left, z up. Lengths [m], angles [rad].
    robot frame R   the robot's ground frame: origin at the midpoint of its feet on the carpet, x forward
                      (the heading `yaw_rad`), y left, z up. A pose (x, y, yaw) maps R to F:
                      p_F = (x, y) + Rot(yaw) p_R.

Run the vision detector (`runtime.soccer.vision.Detector.detect`) with the camera pose expressed in R
(camera-in-torso from the joint angles, torso attitude from the IMU with its yaw taken away, height
from the legs): its line points and goal posts then come out in R, which is what this module wants.

Motion (`predict`, `predict_table`): every particle moves by the odometry (dx, dy, dyaw) in its own
frame, with Gaussian noise whose spread is proportional to the motion (`MotionNoise`). A joint table's
odometry is its metadata's `net_displacement` (docs/joint-tables.md); partial motions go to `predict`
(`runtime.soccer.odometry`: the table's planned motion between frames taken while it plays).

Vision (`update`):
- line points: each white-line point (x, y) in R is put into F by every particle's pose and scored by
  its distance d to the nearest line centre-line (`field_lines(field).distance_m`, precomputed on a
  grid): a truncated Gaussian, cost min((d / σ)², t²) with σ growing with the point's range (far points
  are less exact). Many points of one frame are strongly correlated, so their summed log-likelihood is
  scaled down to at most `effective_line_points` points' worth.
- goal posts: bearing (and ground distance, when the foot is seen) of a post of a known colour against
  the nearer of the two posts of that colour, truncated Gaussian. The two goals' colours differ, which
  is what breaks the field's 180° symmetry. The lines alone are point-symmetric about the centre spot,
  so after `reset_uniform` the filter runs in *symmetric* mode: the second half of the particles is
  the mirror image (x, y, yaw) → (−x, −y, yaw + π) of the first, moved by the same odometry noise and
  rebuilt so at every resampling; the two mirrored hypotheses then carry exactly equal weight and
  neither can die out by chance. The first goal post seen ends symmetric mode (as does `reset` to a
  known pose); from then on the filter is an ordinary particle filter.

Resampling: systematic, when the effective sample size falls under `resample_threshold` × N; a
fraction of the new particles is drawn uniformly over the field (at least `random_fraction`, more when
the recent likelihood falls below the long-run one, "augmented MCL", or below that of a pose that fits) so that a wrong start recovers.
When the last update saw a goal post with its distance, half of those new particles are drawn from it
instead ("sensor resetting"): on the circle of that radius around one of the two posts of its colour,
heading such that the post is at the seen bearing.

Estimate (`estimate`): the densest cluster of particles (mode seeking, so that random particles and a
mirrored hypothesis do not drag the mean), its weighted mean with a circular mean for yaw, its spread
and the weight it carries (`confidence`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.soccer.field import FieldDescription, FieldLines, RobotPose, field_lines
from runtime.soccer.vision.detection import GoalPost
from runtime.soccer.vision.segmentation import Colour
from runtime.table import JointTable

GoalColourName = Literal["yellow", "blue"]


@dataclass(frozen=True)
class MotionNoise:
    """Odometry noise: standard deviations proportional to the motion.

    σ_translation = translation_per_m × |(dx, dy)| + translation_per_rad × |dyaw|   [m], on dx and dy
    σ_rotation    = rotation_per_rad × |dyaw| + rotation_per_m × |(dx, dy)|         [rad], on dyaw
    """

    translation_per_m: float = 0.15
    translation_per_rad: float = 0.03
    rotation_per_rad: float = 0.15
    rotation_per_m: float = 0.10


@dataclass(frozen=True)
class LocalizationParameters:
    """Tuning of the particle filter. Lengths [m], angles [rad]."""

    particle_count: int = 500
    motion: MotionNoise = MotionNoise()
    line_sigma_m: float = 0.06
    """σ of a line point's distance to the nearest line, at range 0."""
    line_sigma_per_m: float = 0.03
    """Growth of that σ with the point's range from the robot [m per m]."""
    line_truncation: float = 2.5
    """A point costs at most this many σ (outliers: unmodelled white, lines seen at the wrong place)."""
    effective_line_points: float = 25.0
    """The line points of one update count as at most this many independent measurements."""
    grid_resolution_m: float = 0.02
    """Cell size of the precomputed distance-to-line grid."""
    grid_margin_m: float = 0.5
    """The grid covers the carpet (field and border strip) plus this margin."""
    post_bearing_sigma_rad: float = math.radians(5.0)
    post_distance_sigma_m: float = 0.1
    post_distance_sigma_per_m: float = 0.05
    post_truncation: float = 3.0
    resample_threshold: float = 0.5
    """Resample when the effective sample size drops below this fraction of the particle count."""
    random_fraction: float = 0.05
    """Least fraction of particles drawn uniformly over the field at each resampling."""
    random_fraction_max: float = 0.3
    good_likelihood: float = 0.5
    """Average likelihood per measurement (0..1) of a pose that fits; the recent average falling
    below it raises the random share towards `random_fraction_max` (a wrong start)."""
    likelihood_rate_slow: float = 0.02
    """Rates of the long-run and recent average likelihood (augmented MCL)."""
    likelihood_rate_fast: float = 0.3
    roughening_m: float = 0.01
    """σ of the jitter added to resampled particles [m] (keeps copies from collapsing)."""
    roughening_rad: float = math.radians(0.5)
    cluster_radius_m: float = 0.4
    """Kernel size of the mode-seeking estimate."""
    cluster_radius_rad: float = math.radians(25.0)


@dataclass(frozen=True)
class PostObservation:
    """A goal post seen from the robot, in R.

    Attributes:
        colour: the goal's colour.
        bearing_rad: direction of the post's axis from the robot's origin, atan2(y_R, x_R) [rad].
        distance_m: ground distance from the robot's origin to the post's axis [m]; None if its foot is
            not seen (then only the bearing counts).
    """

    colour: GoalColourName
    bearing_rad: float
    distance_m: float | None = None


def post_observations(posts: Sequence[GoalPost], camera_yaw_in_robot_rad: float) -> list[PostObservation]:
    """`PostObservation`s of the detector's goal posts, found with the camera pose in R: from the
    foot's ground point when seen, otherwise from the bearing in the camera plus the camera's yaw in R
    (the heading of the camera's x axis on the ground) [rad]."""
    observations = []
    for post in posts:
        colour: GoalColourName = "yellow" if post.colour == Colour.YELLOW else "blue"
        foot = np.asarray(post.position_on_ground_m, dtype=float)
        if post.foot_visible and np.all(np.isfinite(foot[:2])):
            observations.append(
                PostObservation(colour, math.atan2(foot[1], foot[0]), math.hypot(foot[0], foot[1]))
            )
        else:
            observations.append(
                PostObservation(colour, float(wrap_angle(camera_yaw_in_robot_rad + post.bearing_rad)))
            )
    return observations


@dataclass(frozen=True)
class PoseEstimate:
    """The filter's pose estimate in F with its spread.

    Attributes:
        x_m, y_m, yaw_rad: weighted mean of the main cluster (circular mean for yaw).
        std_x_m, std_y_m, std_yaw_rad: weighted standard deviations in that cluster.
        confidence: weight of the particles in that cluster, 0..1 (about 0.5 for two mirrored
            hypotheses of equal weight).
    """

    x_m: float
    y_m: float
    yaw_rad: float
    std_x_m: float
    std_y_m: float
    std_yaw_rad: float
    confidence: float

    @property
    def pose(self) -> RobotPose:
        return RobotPose(self.x_m, self.y_m, self.yaw_rad)

    @property
    def std_position_m(self) -> float:
        """sqrt(σ_x² + σ_y²) [m]."""
        return math.hypot(self.std_x_m, self.std_y_m)


class ParticleFilter:
    """Monte Carlo localization on one field; see the module docstring.

    State: `particles` (N, 3) as (x [m], y [m], yaw [rad]) in F, `weights` (N,) summing to 1.
    """

    def __init__(
        self,
        field: FieldDescription,
        parameters: LocalizationParameters | None = None,
        rng: np.random.Generator | None = None,
    ):
        self.field = field
        self.parameters = parameters or LocalizationParameters()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.lines: FieldLines = field_lines(field)
        half_length, half_width = field.dimensions.length_m / 2, field.dimensions.width_m / 2
        border = field.dimensions.border_strip_width_m
        self.carpet_half_extent_m = np.array([half_length + border, half_width + border])
        self._build_grid()
        post_y = field.goals.inner_width_m / 2 + field.goals.post_diameter_m / 2
        self.post_positions_m: dict[GoalColourName, np.ndarray] = {
            field.goals.colour_at_positive_x: np.array([[half_length, post_y], [half_length, -post_y]]),
            field.goals.colour_at_negative_x: np.array([[-half_length, post_y], [-half_length, -post_y]]),
        }
        n = self.parameters.particle_count
        if n < 2 or n % 2:
            raise ValueError(f"expected an even particle count of at least 2, found {n}")
        self.symmetric = True
        """Mirrored halves (see the module docstring); True until a goal post is seen."""
        self.particles = np.zeros((n, 3))
        self.weights = np.full(n, 1.0 / n)
        self._likelihood_slow = 0.0
        self._likelihood_fast = 0.0
        self._estimate: PoseEstimate | None = None
        self._last_ranged_posts: list[PostObservation] = []
        self.reset_uniform()

    # ------------------------------------------------------------------------------------------
    # Initialisation

    def _build_grid(self) -> None:
        """Distance to the nearest line centre-line [m] on a grid over the carpet plus a margin."""
        p = self.parameters
        extent = self.carpet_half_extent_m + p.grid_margin_m
        self._grid_origin_m = -extent
        self._grid_inverse_resolution = 1.0 / p.grid_resolution_m
        nx, ny = (np.ceil(2 * extent / p.grid_resolution_m).astype(int) + 1).tolist()
        xs = self._grid_origin_m[0] + p.grid_resolution_m * np.arange(nx)
        ys = self._grid_origin_m[1] + p.grid_resolution_m * np.arange(ny)
        grid = np.empty((ny, nx), dtype=np.float32)
        rows_per_chunk = max(1, 20000 // nx)
        for start in range(0, ny, rows_per_chunk):
            gx, gy = np.meshgrid(xs, ys[start : start + rows_per_chunk])
            distances = self.lines.distance_m(np.stack([gx.ravel(), gy.ravel()], axis=1))
            grid[start : start + rows_per_chunk] = distances.reshape(gx.shape)
        self._grid = grid
        self._grid_flat = grid.ravel()
        self._grid_shape = (ny, nx)

    def line_distance_m(self, points_xy_m: np.ndarray) -> np.ndarray:
        """Distance of points (..., 2) in F to the nearest line centre-line from the grid [m] (nearest
        cell; points off the grid take the distance at its edge)."""
        points = np.asarray(points_xy_m, dtype=float)
        return self._lookup(points[..., 0], points[..., 1])

    def _lookup(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        ny, nx = self._grid_shape
        scale = self._grid_inverse_resolution
        ix = np.clip((x - self._grid_origin_m[0]) * scale + 0.5, 0, nx - 1).astype(np.intp)
        iy = np.clip((y - self._grid_origin_m[1]) * scale + 0.5, 0, ny - 1).astype(np.intp)
        result: np.ndarray = self._grid_flat[iy * nx + ix]
        return result

    def _uniform(self, count: int) -> np.ndarray:
        """Poses uniformly over the carpet with uniform heading, (count, 3)."""
        extent = self.carpet_half_extent_m
        xy = self.rng.uniform(-extent, extent, size=(count, 2))
        yaw = self.rng.uniform(-math.pi, math.pi, size=count)
        return np.column_stack([xy, yaw])

    def _from_posts(self, count: int, posts: Sequence[PostObservation]) -> np.ndarray:
        """Poses (count, 3) that see one of `posts` (with distance) where it was seen, (count, 3)."""
        choice = self.rng.integers(len(posts), size=count)
        which = self.rng.integers(2, size=count)
        p = self.parameters
        result = np.empty((count, 3))
        for k, post in enumerate(posts):
            rows = np.flatnonzero(choice == k)
            if post.distance_m is None:
                raise ValueError("_from_posts needs posts seen with their distance")
            sigma = p.post_distance_sigma_m + p.post_distance_sigma_per_m * post.distance_m
            distance = post.distance_m + sigma * self.rng.normal(size=len(rows))
            around = self.rng.uniform(-math.pi, math.pi, size=len(rows))
            known = self.post_positions_m[post.colour][which[rows]]
            result[rows, 0] = known[:, 0] + distance * np.cos(around)
            result[rows, 1] = known[:, 1] + distance * np.sin(around)
            bearing = post.bearing_rad + p.post_bearing_sigma_rad * self.rng.normal(size=len(rows))
            result[rows, 2] = wrap_angle(around + math.pi - bearing)
        return result

    def _reset_weights(self) -> None:
        n = len(self.particles)
        self.weights = np.full(n, 1.0 / n)
        self._likelihood_slow = self._likelihood_fast = 0.0
        self._estimate = None

    @staticmethod
    def mirrored(particles: np.ndarray) -> np.ndarray:
        """Poses (…, 3) turned by 180° about the centre spot: (x, y, yaw) → (−x, −y, yaw + π)."""
        result = np.asarray(particles, dtype=float) * np.array([-1.0, -1.0, 1.0])
        result[..., 2] = wrap_angle(result[..., 2] + math.pi)
        return result

    def _symmetrize(self) -> None:
        half = len(self.particles) // 2
        self.particles[half:] = self.mirrored(self.particles[:half])

    def reset_uniform(self) -> None:
        """Forget the pose: particles uniform over the carpet and in heading, mirrored halves
        (symmetric mode until a goal post is seen)."""
        self.particles = self._uniform(self.parameters.particle_count)
        self.symmetric = True
        self._symmetrize()
        self._reset_weights()

    def reset(self, pose: RobotPose, std_xy_m: float = 0.1, std_yaw_rad: float = math.radians(5.0)) -> None:
        """Particles Gaussian around a known pose in F."""
        n = self.parameters.particle_count
        noise = self.rng.normal(size=(n, 3)) * np.array([std_xy_m, std_xy_m, std_yaw_rad])
        self.particles = np.array([pose.x_m, pose.y_m, pose.yaw_rad]) + noise
        self.particles[:, 2] = wrap_angle(self.particles[:, 2])
        self.symmetric = False
        self._reset_weights()

    # ------------------------------------------------------------------------------------------
    # Motion

    def predict(self, dx_m: float, dy_m: float, dyaw_rad: float, share: float = 1.0) -> None:
        """Move every particle by odometry (dx, dy) [m] and dyaw [rad] in its own robot frame R (the
        displacement of the motion's end in its start frame), with noise proportional to it. A part of
        a longer motion (a table) that is its `share` (0..1] has its noise scaled by 1/√share, so that
        the parts' variances add up to the whole motion's (`runtime.soccer.odometry`)."""
        if not 0.0 < share <= 1.0:
            raise ValueError(f"expected a share of a motion in (0, 1], found {share}")
        motion = self.parameters.motion
        translation = math.hypot(dx_m, dy_m)
        scale = 1.0 / math.sqrt(share)
        sigma_t = scale * (
            motion.translation_per_m * translation + motion.translation_per_rad * abs(dyaw_rad)
        )
        sigma_r = scale * (motion.rotation_per_rad * abs(dyaw_rad) + motion.rotation_per_m * translation)
        n = len(self.particles)
        noise = self.rng.normal(size=(3, n // 2 if self.symmetric else n))
        if self.symmetric:  # mirrored particles move alike and stay mirrored
            noise = np.concatenate([noise, noise], axis=1)
        dx = dx_m + sigma_t * noise[0]
        dy = dy_m + sigma_t * noise[1]
        dyaw = dyaw_rad + sigma_r * noise[2]
        yaw = self.particles[:, 2]
        c, s = np.cos(yaw), np.sin(yaw)
        self.particles[:, 0] += c * dx - s * dy
        self.particles[:, 1] += s * dx + c * dy
        self.particles[:, 2] = wrap_angle(yaw + dyaw)
        self._estimate = None

    def predict_displacement(self, net_displacement: Mapping[str, float], fraction: float = 1.0) -> None:
        """`predict` by a joint table's `net_displacement` {dx_m, dy_m, dyaw_rad}, or a `fraction` of
        it (the part of the gait executed so far, as a straight-line share: exact for straight walks
        and turns in place, approximate for walks that turn)."""
        self.predict(
            fraction * float(net_displacement["dx_m"]),
            fraction * float(net_displacement["dy_m"]),
            fraction * float(net_displacement["dyaw_rad"]),
        )

    def predict_table(self, table: JointTable) -> None:
        """`predict` by the odometry of a whole executed joint table."""
        self.predict_displacement(table.metadata["net_displacement"])

    # ------------------------------------------------------------------------------------------
    # Vision

    def line_log_likelihood(self, points_xy_in_robot_m: np.ndarray) -> np.ndarray:
        """Log-likelihood (N,) of white-line points (M, 2) in R for every particle (see the module
        docstring); zero for no points."""
        points = np.asarray(points_xy_in_robot_m, dtype=float).reshape(-1, 2)
        points = points[np.all(np.isfinite(points), axis=1)]
        n = len(self.particles)
        if len(points) == 0:
            return np.zeros(n)
        p = self.parameters
        ranges = np.hypot(points[:, 0], points[:, 1])
        inverse_sigma = (1.0 / (p.line_sigma_m + p.line_sigma_per_m * ranges)).astype(np.float32)
        # grid cell coordinates of every (particle, point), in float32 (twice as fast as float64; the
        # cells are 2 cm, so float32's 1e-7 relative precision is plenty)
        ny, nx = self._grid_shape
        scale_grid = self._grid_inverse_resolution
        yaw = self.particles[:, 2:3]
        c = (np.cos(yaw) * scale_grid).astype(np.float32)
        s = (np.sin(yaw) * scale_grid).astype(np.float32)
        u0 = ((self.particles[:, 0:1] - self._grid_origin_m[0]) * scale_grid + 0.5).astype(np.float32)
        v0 = ((self.particles[:, 1:2] - self._grid_origin_m[1]) * scale_grid + 0.5).astype(np.float32)
        px, py = points[None, :, 0].astype(np.float32), points[None, :, 1].astype(np.float32)
        u = u0 + c * px - s * py
        v = v0 + s * px + c * py
        np.clip(u, 0, nx - 1, out=u)
        np.clip(v, 0, ny - 1, out=v)
        normalized = self._grid_flat.take(v.astype(np.int32) * nx + u.astype(np.int32)) * inverse_sigma
        cost = np.minimum(normalized * normalized, np.float32(p.line_truncation**2))
        scale = min(1.0, p.effective_line_points / len(points))
        result: np.ndarray = np.asarray(-0.5 * scale * np.sum(cost, axis=1, dtype=np.float64))
        return result

    def post_log_likelihood(self, posts: Sequence[PostObservation]) -> np.ndarray:
        """Log-likelihood (N,) of goal-post observations for every particle; each observation is matched
        to the nearer (in cost) of the two posts of its colour."""
        p = self.parameters
        total = np.zeros(len(self.particles))
        x, y, yaw = self.particles[:, 0:1], self.particles[:, 1:2], self.particles[:, 2:3]
        c, s = np.cos(yaw), np.sin(yaw)
        for post in posts:
            known = self.post_positions_m[post.colour]  # (2, 2)
            dx, dy = known[None, :, 0] - x, known[None, :, 1] - y
            forward, left = c * dx + s * dy, -s * dx + c * dy
            bearing_error = (
                wrap_angle(post.bearing_rad - np.arctan2(left, forward)) / p.post_bearing_sigma_rad
            )
            cost = bearing_error * bearing_error
            if post.distance_m is not None:
                sigma = p.post_distance_sigma_m + p.post_distance_sigma_per_m * post.distance_m
                distance_error = (np.hypot(forward, left) - post.distance_m) / sigma
                cost = cost + distance_error * distance_error
            total -= 0.5 * np.minimum(np.min(cost, axis=1), p.post_truncation**2)
        return total

    def update(
        self,
        line_points_xy_in_robot_m: np.ndarray | None = None,
        posts: Sequence[PostObservation] = (),
        weight: float = 1.0,
    ) -> None:
        """Weigh the particles by one frame's line points (M, 2) in R and goal posts; resample when the
        effective sample size is low. No-op without measurements.

        `weight` in (0, 1] tempers the frame's log-likelihood: frames taken in quick succession see
        nearly the same lines from nearly the same place, so their errors are not independent; one of
        `1 / weight` such frames counts as `weight` of an independent view (the likelihood averages of
        the augmented MCL move by `weight` of their rates, so they keep their time constants)."""
        if not 0.0 < weight <= 1.0:
            raise ValueError(f"expected a measurement weight in (0, 1], found {weight}")
        points = (
            np.zeros((0, 2))
            if line_points_xy_in_robot_m is None
            else np.asarray(line_points_xy_in_robot_m, dtype=float).reshape(-1, 2)
        )
        if len(points) == 0 and not posts:
            return
        if posts and self.symmetric:
            self.symmetric = False
        self._last_ranged_posts = [post for post in posts if post.distance_m is not None]
        log_likelihood = weight * (self.line_log_likelihood(points) + self.post_log_likelihood(posts))
        # average likelihood per measurement (scale-free) for the augmented-MCL random share
        measurements = min(float(len(points)), self.parameters.effective_line_points) + len(posts)
        per_measurement = np.exp(log_likelihood / (weight * max(measurements, 1.0)))
        average = float(np.sum(self.weights * per_measurement))
        p = self.parameters
        if self._likelihood_slow == 0.0:
            self._likelihood_slow = self._likelihood_fast = average
        else:
            self._likelihood_slow += weight * p.likelihood_rate_slow * (average - self._likelihood_slow)
            self._likelihood_fast += weight * p.likelihood_rate_fast * (average - self._likelihood_fast)
        log_weights = np.log(np.maximum(self.weights, 1e-300)) + log_likelihood
        log_weights -= np.max(log_weights)
        weights = np.exp(log_weights)
        self.weights = weights / np.sum(weights)
        self._estimate = None
        if self.effective_sample_size < p.resample_threshold * len(self.particles):
            self.resample()

    @property
    def effective_sample_size(self) -> float:
        """1 / Σ w² (N for equal weights, 1 for one particle carrying all)."""
        return float(1.0 / np.sum(self.weights * self.weights))

    def random_share(self) -> float:
        """Fraction of particles the next resampling draws uniformly over the field."""
        p = self.parameters
        augmented = 0.0
        if self._likelihood_slow > 0.0:
            augmented = max(
                0.0,
                1.0 - self._likelihood_fast / self._likelihood_slow,
                1.0 - self._likelihood_fast / p.good_likelihood,
            )
        return min(p.random_fraction_max, max(p.random_fraction, augmented))

    def resample(self) -> None:
        """Systematic resampling with a share of uniform random particles and a little roughening."""
        p = self.parameters
        n = len(self.particles)
        drawn = n // 2 if self.symmetric else n
        random_count = round(self.random_share() * drawn)
        kept = drawn - random_count
        positions = (self.rng.random() + np.arange(kept)) / kept
        cumulative = np.cumsum(self.weights)
        cumulative[-1] = 1.0
        chosen = self.particles[np.searchsorted(cumulative, positions)]
        chosen = chosen + self.rng.normal(size=chosen.shape) * np.array(
            [p.roughening_m, p.roughening_m, p.roughening_rad]
        )
        from_posts = random_count // 2 if self._last_ranged_posts and not self.symmetric else 0
        new = np.concatenate(
            [
                chosen,
                self._from_posts(from_posts, self._last_ranged_posts),
                self._uniform(random_count - from_posts),
            ]
        )
        new[:, 2] = wrap_angle(new[:, 2])
        self.particles = np.concatenate([new, self.mirrored(new)]) if self.symmetric else new
        self.weights = np.full(n, 1.0 / n)
        self._estimate = None

    # ------------------------------------------------------------------------------------------
    # Estimate

    def _kernel(self, centre: np.ndarray, particles: np.ndarray) -> np.ndarray:
        p = self.parameters
        d_xy = (particles[..., :2] - centre[..., :2]) / p.cluster_radius_m
        d_yaw = wrap_angle(particles[..., 2] - centre[..., 2]) / p.cluster_radius_rad
        result: np.ndarray = np.exp(-0.5 * (np.sum(d_xy * d_xy, axis=-1) + d_yaw * d_yaw))
        return result

    def estimate(self, candidates: int = 32) -> PoseEstimate:
        """The main cluster's weighted mean pose and spread (cached until the particles change)."""
        if self._estimate is not None:
            return self._estimate
        particles, weights = self.particles, self.weights
        # candidates drawn by weight; the one with the most weight around it seeds a mean shift
        cumulative = np.cumsum(weights)
        picks = np.searchsorted(cumulative, (np.arange(candidates) + 0.5) / candidates * cumulative[-1])
        seeds = particles[np.minimum(picks, len(particles) - 1)]
        density = np.sum(self._kernel(seeds[:, None, :], particles[None]) * weights, axis=1)
        centre = seeds[int(np.argmax(density))].copy()
        for _ in range(4):
            kernel = self._kernel(centre, particles) * weights
            total = float(np.sum(kernel))
            offset_yaw = wrap_angle(particles[:, 2] - centre[2])
            centre = np.array(
                [
                    np.sum(kernel * particles[:, 0]) / total,
                    np.sum(kernel * particles[:, 1]) / total,
                    float(wrap_angle(centre[2] + np.sum(kernel * offset_yaw) / total)),
                ]
            )
        # the cluster: particles within 2 kernel radii (Mahalanobis); its weight, mean and spread
        kernel = self._kernel(centre, particles)
        members = kernel > math.exp(-0.5 * 4.0)
        w = weights * members
        confidence = float(np.sum(w))
        w = w / confidence
        offset = particles - centre
        offset[:, 2] = wrap_angle(offset[:, 2])
        mean_offset = w @ offset
        spread = np.sqrt(np.maximum(w @ (offset - mean_offset) ** 2, 0.0))
        mean = centre + mean_offset
        self._estimate = PoseEstimate(
            x_m=float(mean[0]),
            y_m=float(mean[1]),
            yaw_rad=float(wrap_angle(mean[2])),
            std_x_m=float(spread[0]),
            std_y_m=float(spread[1]),
            std_yaw_rad=float(spread[2]),
            confidence=confidence,
        )
        return self._estimate

    def fraction_near(
        self, pose: RobotPose, radius_m: float = 0.5, radius_rad: float = math.radians(30)
    ) -> float:
        """Weight of the particles within `radius_m` and `radius_rad` of a pose (diagnostics, tests)."""
        near = (np.hypot(self.particles[:, 0] - pose.x_m, self.particles[:, 1] - pose.y_m) < radius_m) & (
            np.abs(wrap_angle(self.particles[:, 2] - pose.yaw_rad)) < radius_rad
        )
        return float(np.sum(self.weights[near]))
