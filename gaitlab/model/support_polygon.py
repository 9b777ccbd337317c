"""Support polygons on the ground plane: convex hull, edge half-planes and the CoM's margin.

A polygon is given by its vertices in counter-clockwise order, shape (n, 2) [m]. Edge k runs from
vertex k to vertex k+1; its half-plane is `a_k · p ≤ b_k` with `a_k` the unit outward normal, so
`b_k − a_k · p` is the distance of p inside edge k (negative outside).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import reduce

import numpy as np


def convex_hull(points_xy_m: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points, counter-clockwise, collinear points dropped (Andrew's monotone chain).

    Points are first snapped to a 1 nm grid: rounding noise (x = 0.1 vs 0.10000000000000002) would
    otherwise reorder nearly vertical runs of points and break the chain.
    """
    snapped = np.round(np.asarray(points_xy_m, dtype=float), 9)
    points = sorted({(float(x), float(y)) for x, y in snapped})
    if len(points) < 3:
        raise ValueError(f"a support polygon needs at least 3 distinct points, got {len(points)}")

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in points:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(points):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    hull = np.array(lower[:-1] + upper[:-1])
    if len(hull) < 3:
        raise ValueError("the support points are collinear: the polygon has no area")
    return hull


def edge_halfplanes(polygon_xy_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) with a (n, 2) unit outward normals and b (n,) offsets [m]: inside ⇔ a·p ≤ b for all edges."""
    start = np.asarray(polygon_xy_m)
    edge = np.roll(start, -1, axis=0) - start
    normal = np.column_stack([edge[:, 1], -edge[:, 0]])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return normal, np.einsum("ij,ij->i", normal, start)


@dataclass(frozen=True)
class Margin:
    """Signed distance of a point to a polygon's boundary [m] (positive inside) and the nearest edge."""

    distance_m: float
    edge_index: int
    nearest_point_xy_m: np.ndarray


def signed_distance(polygon_xy_m: np.ndarray, point_xy_m: np.ndarray) -> Margin:
    """Exact signed Euclidean distance from `point_xy_m` to the boundary of a convex polygon."""
    start = np.asarray(polygon_xy_m, dtype=float)
    point = np.asarray(point_xy_m, dtype=float)
    edge = np.roll(start, -1, axis=0) - start
    along = np.clip(np.einsum("ij,ij->i", point - start, edge) / np.einsum("ij,ij->i", edge, edge), 0.0, 1.0)
    nearest = start + along[:, None] * edge
    distances = np.linalg.norm(nearest - point, axis=1)
    k = int(np.argmin(distances))
    a, b = edge_halfplanes(start)
    inside = bool(np.all(a @ point <= b))
    return Margin(float(distances[k] if inside else -distances[k]), k, nearest[k])


def separating_gap_m(a_xy_m: np.ndarray, b_xy_m: np.ndarray) -> np.ndarray:
    """Separating-axis gap between convex polygons a and b, both (n, k, 2), pairwise per row [m]:
    positive when they are apart (a lower bound of their distance), negative when they overlap."""
    following = [np.r_[1 : polygon.shape[1], 0] for polygon in (a_xy_m, b_xy_m)]
    edges = np.concatenate([a_xy_m[:, following[0]] - a_xy_m, b_xy_m[:, following[1]] - b_xy_m], axis=1)
    return _separation_along_edges(a_xy_m, b_xy_m, edges)


PRUNING_SLACK_M = 1e-9
"""Rounding allowance of `smallest_separating_gaps_m`'s bound [m]."""


def smallest_separating_gaps_m(a_xy_m: np.ndarray, b_xy_m: np.ndarray) -> np.ndarray:
    """`separating_gap_m` of the rows where it may be the smallest, +inf elsewhere: the same minimum at
    the same first row (NaN included), for a fraction of the work when few rows come close.

    The gap is the largest separation over every edge normal, so the separation along a's first two
    edge normals alone bounds it from below; rows whose bound exceeds (by `PRUNING_SLACK_M`) the gap
    of the row with the least bound cannot hold the minimum and are left out, unless a corner is not
    finite or an edge has no length (their gap is NaN)."""
    gap = np.full(len(a_xy_m), np.inf)
    if len(gap) == 0:
        return gap
    bound = _separation_along_edges(a_xy_m, b_xy_m, a_xy_m[:, 1:3] - a_xy_m[:, 0:2])
    first = int(np.argmin(np.where(np.isnan(bound), -np.inf, bound)))
    best = separating_gap_m(a_xy_m[first : first + 1], b_xy_m[first : first + 1])[0]
    degenerate = np.zeros(len(gap), dtype=bool)
    for polygon in (a_xy_m, b_xy_m):
        edges = np.roll(polygon, -1, axis=1) - polygon
        length = np.hypot(edges[..., 0], edges[..., 1])
        for corner in range(polygon.shape[1]):  # corner by corner, as in `_separation_along_edges`
            x, y = polygon[:, corner, 0], polygon[:, corner, 1]
            degenerate |= ~np.isfinite(x) | ~np.isfinite(y) | (length[:, corner] == 0)
    rows = np.flatnonzero(~(bound > best + PRUNING_SLACK_M) | degenerate)
    gap[rows] = separating_gap_m(a_xy_m[rows], b_xy_m[rows])
    return gap


def _separation_along_edges(a_xy_m: np.ndarray, b_xy_m: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Largest separation of polygons a and b (n, k, 2) along the normals of `edges` (n, e, 2) [m]."""
    length = np.hypot(edges[..., 0], edges[..., 1])
    normal_x, normal_y = -edges[..., 1] / length, edges[..., 0] / length

    def extremes(polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n, e) least and greatest projection of the corners on every edge normal. One corner at a
        time: numpy reduces a short last axis several times slower than it compares two arrays."""
        projections = [
            normal_x * polygon[:, corner, 0, None] + normal_y * polygon[:, corner, 1, None]
            for corner in range(polygon.shape[1])
        ]
        return reduce(np.minimum, projections), reduce(np.maximum, projections)

    (a_low, a_high), (b_low, b_high) = extremes(a_xy_m), extremes(b_xy_m)
    separation = np.maximum(b_low - a_high, a_low - b_high)
    return reduce(np.maximum, [separation[:, edge] for edge in range(separation.shape[1])])
