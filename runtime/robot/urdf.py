"""URDF validation with line numbers, before pinocchio or MuJoCo sees the file.

pinocchio and MuJoCo accept many broken URDFs silently (a negative mass, a non-physical inertia)
or fail with messages that name no line. This reader checks the structure and physics a gait
toolchain relies on and reports each fault with file, line and column.
"""

from __future__ import annotations

import math
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from runtime.errors import InputError, Problem, did_you_mean

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


@dataclass
class XmlElement:
    """An XML element with its 1-based source position."""

    tag: str
    attributes: dict[str, str]
    line: int
    column: int
    children: list[XmlElement] = field(default_factory=list)

    def find(self, tag: str) -> XmlElement | None:
        return next((c for c in self.children if c.tag == tag), None)

    def find_all(self, tag: str) -> list[XmlElement]:
        return [c for c in self.children if c.tag == tag]


@dataclass(frozen=True)
class UrdfJoint:
    """A URDF joint as written. Angles [rad], effort [N·m], velocity [rad/s]."""

    name: str
    type: str
    parent: str
    child: str
    lower: float
    upper: float
    effort: float
    velocity: float
    line: int


@dataclass(frozen=True)
class UrdfInfo:
    """What the validator read: link names, joints by name, the root link."""

    path: Path
    name: str
    links: tuple[str, ...]
    joints: dict[str, UrdfJoint]
    root_link: str
    link_lines: dict[str, int]


def parse_xml(path: Path) -> XmlElement:
    """Parse an XML file into `XmlElement`s keeping line and column; refuses malformed XML."""
    try:
        data = path.read_bytes()
    except OSError as error:
        raise InputError.single(path, f"cannot read file: {error.strerror}") from None
    parser = xml.parsers.expat.ParserCreate()
    stack: list[XmlElement] = []
    roots: list[XmlElement] = []

    def start(tag: str, attributes: dict[str, str]) -> None:
        element = XmlElement(tag, attributes, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)

    def end(_tag: str) -> None:
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as error:
        raise InputError.single(
            path,
            f"malformed XML: {xml.parsers.expat.ErrorString(error.code)}",
            error.lineno,
            error.offset + 1,
        ) from None
    return roots[0]


class _Collector:
    def __init__(self, path: Path):
        self.path = path
        self.problems: list[Problem] = []

    def add(self, element: XmlElement, where: str, message: str) -> None:
        self.problems.append(Problem(self.path, element.line, element.column, where, message))

    def number(self, element: XmlElement, where: str, attribute: str, default: float | None = None) -> float:
        text = element.attributes.get(attribute)
        if text is None:
            if default is None:
                self.add(element, where, f"missing attribute '{attribute}'")
                return math.nan
            return default
        try:
            value = float(text)
        except ValueError:
            self.add(element, where, f"attribute '{attribute}': expected a number, found {text!r}")
            return math.nan
        if not math.isfinite(value):
            self.add(element, where, f"attribute '{attribute}': expected a finite number, found {text!r}")
        return value

    def vector(self, element: XmlElement, where: str, attribute: str, default: str) -> np.ndarray:
        text = element.attributes.get(attribute, default)
        try:
            values = np.array([float(x) for x in text.split()])
        except ValueError:
            values = np.array([])
        if values.shape != (3,) or not np.all(np.isfinite(values)):
            self.add(element, where, f"attribute '{attribute}': expected 3 finite numbers, found {text!r}")
            return np.full(3, math.nan)
        return values


def _check_inertial(c: _Collector, link: XmlElement, name: str) -> None:
    inertial = link.find("inertial")
    if inertial is None:
        return
    where = f"link[{name}].inertial"
    mass_element = inertial.find("mass")
    if mass_element is None:
        c.add(inertial, where, "missing <mass>")
    else:
        mass = c.number(mass_element, where + ".mass", "value")
        if mass <= 0:
            c.add(mass_element, where + ".mass", f"mass must be positive, found {mass:g} kg")
    inertia_element = inertial.find("inertia")
    if inertia_element is None:
        c.add(inertial, where, "missing <inertia>")
        return
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    ixx, ixy, ixz, iyy, iyz, izz = (c.number(inertia_element, where + ".inertia", k) for k in keys)
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    if not np.all(np.isfinite(tensor)):
        return
    principal = np.linalg.eigvalsh(tensor)
    if principal[0] <= 0:
        c.add(
            inertia_element,
            where + ".inertia",
            f"inertia is not positive definite (principal moments {principal})",
        )
    elif principal[2] > principal[0] + principal[1] + 1e-12 * principal[2]:
        c.add(
            inertia_element,
            where + ".inertia",
            f"principal moments {principal} violate the triangle inequality (no rigid body has them)",
        )


def _check_joint(c: _Collector, joint: XmlElement, links: dict[str, XmlElement]) -> UrdfJoint | None:
    name = joint.attributes.get("name", "")
    where = f"joint[{name}]"
    if not name:
        c.add(joint, "joint", "missing attribute 'name'")
        return None
    kind = joint.attributes.get("type", "")
    if kind not in JOINT_TYPES:
        c.add(
            joint,
            where,
            f"type: expected one of {', '.join(JOINT_TYPES)}, found {kind!r}{did_you_mean(kind, JOINT_TYPES)}",
        )
        return None
    ends = {}
    for role in ("parent", "child"):
        element = joint.find(role)
        link_name = element.attributes.get("link", "") if element is not None else ""
        if element is None or not link_name:
            c.add(joint, where, f"missing <{role} link=...>")
            return None
        if link_name not in links:
            c.add(element, f"{where}.{role}", f"no link named '{link_name}'{did_you_mean(link_name, links)}")
            return None
        ends[role] = link_name
    origin = joint.find("origin")
    if origin is not None:
        c.vector(origin, where + ".origin", "xyz", "0 0 0")
        c.vector(origin, where + ".origin", "rpy", "0 0 0")
    lower = upper = effort = velocity = math.nan
    if kind in ("revolute", "continuous", "prismatic"):
        axis = joint.find("axis")
        if axis is None:
            c.add(joint, where, "missing <axis xyz=...>: a moving joint needs its axis")
        else:
            vector = c.vector(axis, where + ".axis", "xyz", "")
            if np.all(np.isfinite(vector)) and np.linalg.norm(vector) < 1e-9:
                c.add(axis, where + ".axis", "axis is the zero vector")
        limit = joint.find("limit")
        if limit is None:
            c.add(joint, where, "missing <limit>: effort and velocity limits are required")
        else:
            effort = c.number(limit, where + ".limit", "effort")
            velocity = c.number(limit, where + ".limit", "velocity")
            for value, label in ((effort, "effort"), (velocity, "velocity")):
                if value <= 0:
                    c.add(limit, where + ".limit", f"{label} must be positive, found {value:g}")
            if kind != "continuous":
                lower = c.number(limit, where + ".limit", "lower")
                upper = c.number(limit, where + ".limit", "upper")
                if lower >= upper:
                    c.add(limit, where + ".limit", f"lower ({lower:g}) must be below upper ({upper:g})")
    return UrdfJoint(name, kind, ends["parent"], ends["child"], lower, upper, effort, velocity, joint.line)


def read_urdf(path: Path) -> UrdfInfo:
    """Validate a URDF and return what it declares. Raises `InputError` listing every fault.

    The reading is `runtime.robot.urdf_tree.read_urdf_tree` (which accepts massless frame links);
    this keeps the summary the loader of robot.yaml version 1 uses.
    """
    from runtime.robot.urdf_tree import read_urdf_tree  # urdf_tree builds on this module's checks

    tree = read_urdf_tree(path)
    joints = {
        name: UrdfJoint(j.name, j.type, j.parent, j.child, j.lower, j.upper, j.effort, j.velocity, j.line)
        for name, j in tree.joints.items()
    }
    lines = {name: link.line for name, link in tree.links.items()}
    return UrdfInfo(path, tree.name, tuple(tree.links), joints, tree.root_link, lines)
