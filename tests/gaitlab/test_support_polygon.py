"""Support polygon geometry against brute force."""

from __future__ import annotations

import numpy as np
import pytest

from gaitlab.model.support_polygon import convex_hull, edge_halfplanes, signed_distance


def _brute_force_hull_vertices(points: np.ndarray) -> set[tuple[float, float]]:
    """A point is a hull vertex iff some direction makes it the unique maximum (sampled directions)."""
    angles = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    directions = np.column_stack([np.cos(angles), np.sin(angles)])
    winners = np.argmax(points @ directions.T, axis=0)
    return {tuple(points[i]) for i in set(winners.tolist())}


def test_hull_matches_brute_force() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        points = rng.uniform(-1, 1, (12, 2))
        hull = convex_hull(points)
        assert {tuple(p) for p in hull} == _brute_force_hull_vertices(np.round(points, 9))
        a, b = edge_halfplanes(hull)
        assert np.all(
            points @ a.T <= b + 1e-9
        )  # every point inside every half-plane (vertices snapped to 1 nm)


def test_signed_distance_matches_dense_boundary_sampling() -> None:
    rng = np.random.default_rng(4)
    hull = convex_hull(rng.uniform(-1, 1, (10, 2)))
    boundary = np.concatenate(
        [np.linspace(p, q, 4001) for p, q in zip(hull, np.roll(hull, -1, axis=0), strict=True)]
    )
    a, b = edge_halfplanes(hull)
    for point in rng.uniform(-1.5, 1.5, (200, 2)):
        brute = np.min(np.linalg.norm(boundary - point, axis=1))
        inside = np.all(a @ point <= b)
        margin = signed_distance(hull, point)
        assert margin.distance_m == pytest.approx(brute if inside else -brute, abs=2e-3)
        assert np.linalg.norm(margin.nearest_point_xy_m - point) == pytest.approx(
            abs(margin.distance_m), abs=1e-12
        )


def test_collinear_points_refused() -> None:
    with pytest.raises(ValueError, match="collinear"):
        convex_hull(np.array([[0, 0], [1, 1], [2, 2]]))


def test_rounding_noise_does_not_break_the_hull() -> None:
    """Regression: two feet whose corners carry 1e-17 noise (a turn's re-expressed swing foot)."""
    points = np.array(
        [
            [0.1, 0.05],
            [-0.1, 0.05],
            [-0.1, -0.05],
            [0.1, -0.05],
            [0.10000000000000002, -0.13],
            [-0.09999999999999999, -0.12999999999999998],
            [-0.09999999999999999, -0.22999999999999998],
            [0.10000000000000002, -0.23],
        ]
    )
    hull = convex_hull(points)
    assert len(hull) == 4
    assert np.allclose(
        sorted(map(tuple, hull)), sorted([(-0.1, -0.23), (0.1, -0.23), (0.1, 0.05), (-0.1, 0.05)])
    )


def test_separating_gap_of_rectangles() -> None:
    """Axis-aligned rectangles: the gap is exact (the larger of the x and y gaps); against sampled
    boundaries it never exceeds the true distance, and it is negative exactly when they overlap."""
    from gaitlab.model.support_polygon import separating_gap_m

    rng = np.random.default_rng(5)
    square = np.array([[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]])
    for _ in range(200):
        shift = rng.uniform(-0.35, 0.35, 2)
        yaw = rng.uniform(-0.5, 0.5)
        rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        other = square @ rotation.T + shift
        gap = float(separating_gap_m(square[None], other[None])[0])
        edges = [np.linspace(p, q, 400) for p, q in zip(other, np.roll(other, -1, 0), strict=True)]
        points = np.concatenate(edges)
        inside_a = np.all(np.abs(points) <= [0.1, 0.05], axis=1).any()
        outside = np.maximum(np.abs(points) - [0.1, 0.05], 0.0)
        distance = np.min(np.linalg.norm(outside, axis=1))
        if inside_a or distance == 0.0:
            assert gap <= 1e-9
        else:
            assert 0 < gap <= distance + 1e-9
    for shift in rng.uniform(-0.35, 0.35, (50, 2)):
        gap = float(separating_gap_m(square[None], (square + shift)[None])[0])
        assert gap == pytest.approx(max(abs(shift[0]) - 0.2, abs(shift[1]) - 0.1))


def test_smallest_separating_gaps_keep_the_minimum_of_every_row() -> None:
    """The pruned gaps have the minimum of the full computation at the same first row, skip rows only
    where the full gap is larger, and keep a NaN row (a degenerate edge) as the worst."""
    from gaitlab.model.support_polygon import separating_gap_m, smallest_separating_gaps_m

    rng = np.random.default_rng(11)
    square = np.array([[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]])
    for trial in range(40):
        n = 500
        yaw = rng.uniform(-0.6, 0.6, n)
        rotation = np.stack([np.cos(yaw), -np.sin(yaw), np.sin(yaw), np.cos(yaw)], axis=1).reshape(n, 2, 2)
        spread = 0.05 if trial % 2 else 0.4  # feet close together, or far apart with a few close
        other = np.einsum("nij,kj->nki", rotation, square) + rng.uniform(-spread, spread, (n, 1, 2))
        other[:, :, 1] += 0.2
        a = np.broadcast_to(square, (n, 4, 2))
        full = separating_gap_m(a, other)
        pruned = smallest_separating_gaps_m(a, other)
        assert int(np.argmin(pruned)) == int(np.argmin(full))
        assert pruned.min() == full.min()
        kept = np.isfinite(pruned)
        assert np.array_equal(pruned[kept], full[kept])
        assert np.all(full[~kept] > full.min())
    same = np.broadcast_to(other[3], other.shape)  # ties: every row holds the minimum
    assert np.array_equal(smallest_separating_gaps_m(a, same), separating_gap_m(a, same))
    degenerate = other.copy()
    degenerate[7, 1] = degenerate[7, 0]
    with np.errstate(invalid="ignore"):
        gaps, full = smallest_separating_gaps_m(a, degenerate), separating_gap_m(a, degenerate)
    assert np.isnan(gaps[7]) and np.isnan(full[7])
