"""Mesh files of a URDF found the way ROS tools find them, and read with trimesh.

A `<mesh filename=...>` is resolved as:

- `package://PKG/REL`: the first existing file among, in this order,
  1. the URDF's own folder tree: for the URDF's folder and each folder above it, `D/REL` when `D`
     is the package (its `package.xml` names PKG, or `D` is called PKG), then `D/PKG/REL`;
  2. each folder of the search path (robot.yaml `mesh_search_path`, then `$GAITLAB_PACKAGE_PATH`)
     and then of `$ROS_PACKAGE_PATH` (both `:`-separated): `E/REL` when `E` is the package, and
     `E/PKG/REL`;
- `file:///abs/path`: that path; an absolute path: itself; a relative path: relative to the
  URDF's folder.

A mesh that is not found, or that trimesh cannot read, is an `InputError` naming the URDF line,
the link, the filename as written and every path tried. Mesh vertices are returned in metres in
the geometry's frame, the `<mesh scale>` applied.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from runtime.errors import InputError, Problem
from runtime.robot.urdf_tree import Geometry, UrdfTree

PACKAGE_PATH_VARIABLE = "GAITLAB_PACKAGE_PATH"
"""Environment variable: folders searched for `package://` meshes, before `ROS_PACKAGE_PATH`."""

_PACKAGE_NAME = re.compile(rb"<name>\s*([^<\s]+)\s*</name>")


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh in metres, in its geometry's frame (scale applied)."""

    path: Path
    vertices_m: np.ndarray  # (n, 3)
    faces: np.ndarray  # (m, 3) vertex indices


def _is_package(folder: Path, package: str) -> bool:
    manifest = folder / "package.xml"
    if manifest.is_file():
        found = _PACKAGE_NAME.search(manifest.read_bytes())
        return found is not None and found.group(1).decode() == package
    return folder.name == package


def search_folders(extra: Sequence[Path] = (), environ: Mapping[str, str] | None = None) -> list[Path]:
    """The search path after the URDF's own tree: `extra`, `$GAITLAB_PACKAGE_PATH`, `$ROS_PACKAGE_PATH`."""
    environ = os.environ if environ is None else environ
    folders = list(extra)
    for variable in (PACKAGE_PATH_VARIABLE, "ROS_PACKAGE_PATH"):
        folders += [Path(p) for p in environ.get(variable, "").split(os.pathsep) if p]
    return folders


def candidate_paths(filename: str, urdf_path: Path, folders: Sequence[Path]) -> list[Path]:
    """Every path where `filename` (as written in the URDF) may be, in the order they are tried."""
    base = urdf_path.resolve().parent
    if filename.startswith("file://"):
        return [Path(filename.removeprefix("file://"))]
    if not filename.startswith("package://"):
        path = Path(filename)
        return [path if path.is_absolute() else base / path]
    package, _, relative = filename.removeprefix("package://").partition("/")
    out: list[Path] = []
    for folder in [base, *base.parents]:
        if _is_package(folder, package):
            out.append(folder / relative)
        out.append(folder / package / relative)
    for folder in folders:
        if folder.is_dir() and _is_package(folder, package):
            out.append(folder / relative)
        out.append(folder / package / relative)
    return list(dict.fromkeys(out))


def resolve_mesh(tree: UrdfTree, geometry: Geometry, folders: Sequence[Path]) -> Path:
    """The file of a mesh geometry. Raises `InputError` naming link, filename and every path tried."""
    filename = geometry.mesh_filename or ""
    tried = candidate_paths(filename, tree.path, folders)
    for path in tried:
        if path.is_file():
            return path
    hint = ""
    if filename.startswith("package://"):
        hint = f" (add the folder holding the package to mesh_search_path in robot.yaml, ${PACKAGE_PATH_VARIABLE} or $ROS_PACKAGE_PATH)"
    listing = "; ".join(str(p) for p in tried)
    message = f"mesh '{filename}' of link '{geometry.link}' not found{hint}; tried: {listing}"
    raise InputError([Problem(tree.path, geometry.line, geometry.column, geometry.where, message)])


def load_mesh(tree: UrdfTree, geometry: Geometry, folders: Sequence[Path]) -> Mesh:
    """Find and read a mesh geometry with trimesh; vertices in metres with the `<mesh scale>` applied."""
    import trimesh

    path = resolve_mesh(tree, geometry, folders)
    try:
        loaded = trimesh.load_mesh(path, process=False)
    except Exception as error:  # trimesh raises many types for unreadable files; all mean "cannot read"
        message = f"mesh {path} of link '{geometry.link}' cannot be read: {type(error).__name__}: {error}"
        raise InputError(
            [Problem(tree.path, geometry.line, geometry.column, geometry.where, message)]
        ) from None
    vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=float)
    faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))), dtype=int)
    if len(vertices) == 0 or len(faces) == 0 or not np.all(np.isfinite(vertices)):
        message = f"mesh {path} of link '{geometry.link}' has no finite triangles"
        raise InputError([Problem(tree.path, geometry.line, geometry.column, geometry.where, message)])
    return Mesh(path, vertices * np.asarray(geometry.mesh_scale), faces)
