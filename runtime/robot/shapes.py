"""Points and extents of URDF shapes (box, cylinder, sphere, mesh), in the shape's own frame [m].

`support(geometry, mesh, d)` is the exact support function max over the shape of p·d (unit d): it
gives heights and reaches (`visual_extent_z_m`: a robot's height from its visuals, meshes included). `surface_points` samples the surface (box corners exactly, cylinder
rims, sphere and mesh vertices) for footprints. A cylinder's axis is its frame's z, as in URDF.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from runtime.robot.meshes import Mesh, load_mesh
from runtime.robot.urdf_tree import Geometry, UrdfTree

RIM_SAMPLES = 64
"""Points per cylinder rim in `surface_points`."""


def _need_mesh(geometry: Geometry, mesh: Mesh | None) -> Mesh:
    if mesh is None:
        raise ValueError(f"{geometry.where}: a mesh shape needs its loaded mesh")
    return mesh


def support(geometry: Geometry, mesh: Mesh | None, direction: np.ndarray) -> float:
    """max over the shape of p·direction, p in the shape frame [m]; `direction` a unit vector."""
    d = np.asarray(direction, dtype=float)
    if geometry.kind == "box":
        return float(np.abs(d) @ (np.asarray(geometry.size_m) / 2))
    if geometry.kind == "cylinder":
        radius, length = geometry.size_m
        return float(abs(d[2]) * length / 2 + radius * math.sqrt(max(0.0, 1.0 - d[2] ** 2)))
    if geometry.kind == "sphere":
        return float(geometry.size_m[0])
    return float(np.max(_need_mesh(geometry, mesh).vertices_m @ d))


def surface_points(geometry: Geometry, mesh: Mesh | None) -> np.ndarray:
    """Points on the shape's surface, (n, 3) in the shape frame [m], that hold its extreme points."""
    if geometry.kind == "box":
        half = np.asarray(geometry.size_m) / 2
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return signs * half
    if geometry.kind == "cylinder":
        radius, length = geometry.size_m
        angle = np.linspace(0.0, 2 * math.pi, RIM_SAMPLES, endpoint=False)
        rim = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
        return np.vstack([np.column_stack([rim, np.full(RIM_SAMPLES, z)]) for z in (-length / 2, length / 2)])
    if geometry.kind == "sphere":
        k = np.arange(400) + 0.5  # Fibonacci points, then the six poles
        polar, azimuth = np.arccos(1 - 2 * k / 400), math.pi * (1 + 5**0.5) * k
        points = np.column_stack(
            [np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), np.cos(polar)]
        )
        return geometry.size_m[0] * np.vstack([points, np.eye(3), -np.eye(3)])
    return _need_mesh(geometry, mesh).vertices_m


def visual_extent_z_m(
    tree: UrdfTree, folders: Sequence[Path], q: dict[str, float] | None = None
) -> tuple[float, float]:
    """(lowest, highest) z of all visual geometry in the root frame at joint angles `q` [m].

    Meshes are read (a missing one is an `InputError` naming link and paths); a URDF without any
    visual geometry is a `ValueError`, never an infinite or silently wrong height.
    """
    low, high = math.inf, -math.inf
    for name, link in tree.links.items():
        link_to_root = tree.transform_link_to_root(name, q)
        for geometry in link.visuals:
            mesh = load_mesh(tree, geometry, folders) if geometry.kind == "mesh" else None
            pose = link_to_root @ geometry.transform_geometry_to_link
            up = pose[:3, :3].T @ np.array([0.0, 0.0, 1.0])
            high = max(high, pose[2, 3] + support(geometry, mesh, up))
            low = min(low, pose[2, 3] - support(geometry, mesh, -up))
    if not math.isfinite(high):
        raise ValueError(f"{tree.path}: no visual geometry, so no height")
    return low, high
