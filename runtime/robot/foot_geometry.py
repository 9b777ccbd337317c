"""The sole frame and the contact rectangle of a foot, from the collision geometry under its ankle.

For a foot link F (the link the ankle roll joint moves) the collision shapes of F and of every
link fixed to F are taken at q = 0, in axes parallel to the URDF root's (z up). Their lowest
points, those within `FLAT_TOLERANCE_M` of the lowest, are the footprint; its convex hull is the
support area. The contact rectangle is the hull's bounding rectangle, shrunk about its centre
until its four corners lie inside the hull (a rounded or chamfered sole loses its corners). The
sole frame S sits at the centre of that rectangle on the lowest plane, with the root's axes at
q = 0 (so S is level when the robot stands at zero posture), as a pose relative to F.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from runtime.errors import InputError, Problem
from runtime.robot.meshes import load_mesh
from runtime.robot.shapes import surface_points
from runtime.robot.urdf_tree import UrdfTree, transform

FLAT_TOLERANCE_M = 1e-3
"""Points this close to the lowest point of a foot belong to its flat sole [m]."""

MIN_CONTACT_AREA_M2 = 1e-4
"""A footprint smaller than this (1 cm²) is a point or line contact, not a sole [m²]."""


@dataclass(frozen=True)
class SoleGeometry:
    """A sole derived from a foot's collision geometry. Lengths [m]."""

    foot_link: str
    transform_sole_to_foot: np.ndarray  # 4×4
    contact_corners_in_sole_m: np.ndarray  # (4, 2), counter-clockwise from front-left
    footprint_in_sole_m: np.ndarray  # (k, 2) convex hull of the lowest points
    height_m: float  # vertical extent of the foot's collision geometry above the sole
    shrink: float  # 1.0 when the footprint fills its bounding rectangle
    sources: tuple[str, ...]  # the shapes used, as field paths


def _foot_points(tree: UrdfTree, foot_link: str, folders: Sequence[Path]) -> tuple[np.ndarray, list[str]]:
    """Collision surface points of the foot body in root-parallel axes at the foot origin [m]."""
    foot_to_root = tree.transform_link_to_root(foot_link)
    root_to_foot = np.linalg.inv(foot_to_root)
    points, sources = [], []
    for link in tree.rigid_links(foot_link):
        link_to_foot = root_to_foot @ tree.transform_link_to_root(link)
        for geometry in tree.links[link].collisions:
            mesh = load_mesh(tree, geometry, folders) if geometry.kind == "mesh" else None
            local = surface_points(geometry, mesh)
            in_foot = (link_to_foot @ geometry.transform_geometry_to_link)[:3, :3] @ local.T
            offset = (link_to_foot @ geometry.transform_geometry_to_link)[:3, 3:]
            points.append((foot_to_root[:3, :3] @ (in_foot + offset)).T)
            sources.append(geometry.where)
    return (np.vstack(points) if points else np.zeros((0, 3))), sources


def _inside(hull: ConvexHull, xy: np.ndarray) -> bool:
    return bool(np.all(xy @ hull.equations[:, :2].T + hull.equations[:, 2] <= 1e-9))


def sole_from_collision(
    tree: UrdfTree, foot_link: str, folders: Sequence[Path] = (), flat_tolerance_m: float = FLAT_TOLERANCE_M
) -> SoleGeometry:
    """The sole under `foot_link`. Raises `InputError` when there is no flat collision sole."""
    link = tree.links[foot_link]
    points, sources = _foot_points(tree, foot_link, folders)
    if len(points) == 0:
        message = (
            f"link '{foot_link}' and the links fixed to it have no <collision> geometry: give the sole "
            "as a pose and the contact corners in robot.yaml"
        )
        raise InputError([Problem(tree.path, link.line, link.column, f"link[{foot_link}]", message)])
    lowest = float(points[:, 2].min())
    flat = points[points[:, 2] <= lowest + flat_tolerance_m][:, :2]
    try:
        hull = ConvexHull(flat)
        area = float(hull.volume)  # the area, for a 2-D hull
    except (QhullError, ValueError):
        area = 0.0
    if area < MIN_CONTACT_AREA_M2:
        message = (
            f"the lowest {flat_tolerance_m * 1000:g} mm of the collision geometry under '{foot_link}' "
            f"covers {area * 1e4:.2f} cm² (a point or line contact: spheres, a cylinder on its side, a "
            "rounded sole): give the contact corners in robot.yaml"
        )
        raise InputError([Problem(tree.path, link.line, link.column, f"link[{foot_link}]", message)])
    low, high = flat.min(axis=0), flat.max(axis=0)
    centre, half = (low + high) / 2, (high - low) / 2
    unit = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    shrink, step = 1.0, 0.5
    if not _inside(hull, centre + unit * half):
        shrink = 0.0
        for _ in range(40):  # bisection on the largest scale whose corners are inside
            if _inside(hull, centre + unit * half * (shrink + step)):
                shrink += step
            step /= 2
    rotation_foot_to_root = tree.transform_link_to_root(foot_link)[:3, :3]
    origin_aligned = np.array([centre[0], centre[1], lowest])
    sole_to_foot = transform(rotation_foot_to_root.T, rotation_foot_to_root.T @ origin_aligned)
    return SoleGeometry(
        foot_link,
        sole_to_foot,
        unit * half * shrink,
        flat[hull.vertices] - centre,
        float(points[:, 2].max() - lowest),
        shrink,
        tuple(sources),
    )
