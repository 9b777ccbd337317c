"""The whole URDF tree with line numbers: links (inertial, visual and collision geometry), joints
(origin, axis, limits, dynamics), and the zero-posture transforms between links.

`runtime.robot.urdf.read_urdf` checks what the loader of today needs and refuses massless links;
this reader keeps everything a robot's own URDF says, as public humanoid URDFs write it:

- links without `<inertial>`, with mass 0 (camera optical frames, F/T sensor frames), lighter
  than `FRAME_MASS_KG` (CAD exports write 1e-9), or with mass and zero inertia (a point mass) are
  **frames** (`Link.is_frame`); a link with mass must otherwise have a positive definite inertia
  that satisfies the triangle inequality;
- geometry is a box, cylinder, sphere or mesh (`filename` as written, `package://` resolved later
  by `runtime.robot.meshes`, optional `scale`).

Transforms are 4×4 homogeneous matrices; `transform_a_to_b` maps coordinates in frame a to b.
Lengths [m], angles [rad], masses [kg], inertias [kg·m²].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from runtime.errors import InputError
from runtime.robot.urdf import XmlElement, _check_inertial, _check_joint, _Collector, parse_xml

FRAME_MASS_KG = 1e-6
"""Links lighter than this are frames: their mass is left out of the model's bodies [kg]."""

MOVING_TYPES = ("revolute", "continuous", "prismatic")


def rotation_from_rpy(rpy: np.ndarray) -> np.ndarray:
    """URDF rpy (fixed axes x, y, z) → rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll)."""
    import pinocchio as pin

    return np.asarray(pin.rpy.rpyToMatrix(np.asarray(rpy, dtype=float)))


def transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """4×4 homogeneous transform."""
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = translation
    return out


@dataclass(frozen=True)
class Geometry:
    """One `<visual>` or `<collision>` shape of a link.

    `size_m`: box (x, y, z); cylinder (radius, length); sphere (radius,); mesh ().
    """

    link: str
    role: str  # "visual" or "collision"
    index: int
    kind: str  # "box", "cylinder", "sphere" or "mesh"
    size_m: tuple[float, ...]
    transform_geometry_to_link: np.ndarray
    mesh_filename: str | None
    mesh_scale: tuple[float, float, float]
    line: int
    column: int

    @property
    def where(self) -> str:
        """The field path of this shape, e.g. `link[foot_l].collision[0].geometry`."""
        return f"link[{self.link}].{self.role}[{self.index}].geometry"


@dataclass(frozen=True)
class Inertial:
    """Mass [kg], CoM in the link frame [m], inertia about the CoM in link axes [kg·m²]."""

    mass_kg: float
    position_com_in_link_m: np.ndarray
    inertia_in_link_kgm2: np.ndarray


@dataclass(frozen=True)
class Link:
    name: str
    line: int
    column: int
    inertial: Inertial | None
    visuals: tuple[Geometry, ...]
    collisions: tuple[Geometry, ...]

    @property
    def is_frame(self) -> bool:
        """No inertial, negligible mass, or mass without rotational inertia (a point mass)."""
        if self.inertial is None or self.inertial.mass_kg <= FRAME_MASS_KG:
            return True
        return not np.any(self.inertial.inertia_in_link_kgm2)


@dataclass(frozen=True)
class Joint:
    """A joint as written. `axis` is a unit vector in the child frame (zero for fixed joints)."""

    name: str
    type: str
    parent: str
    child: str
    transform_child_to_parent: np.ndarray  # at q = 0: the joint's <origin>
    axis: np.ndarray
    lower: float
    upper: float
    effort: float
    velocity: float
    damping: float | None
    friction: float | None
    line: int
    column: int

    @property
    def moving(self) -> bool:
        return self.type in MOVING_TYPES


@dataclass(frozen=True)
class UrdfTree:
    """A validated URDF: links and joints by name (document order), the root, parent and children."""

    path: Path
    name: str
    links: dict[str, Link]
    joints: dict[str, Joint]
    root_link: str
    parent_joint: dict[str, str] = field(repr=False)  # child link → joint
    child_joints: dict[str, tuple[str, ...]] = field(repr=False)  # link → joints below it

    def moving_joints(self) -> list[str]:
        """Names of the revolute, continuous and prismatic joints, in document order."""
        return [name for name, joint in self.joints.items() if joint.moving]

    def path_from_root(self, link: str) -> list[str]:
        """Joint names from the root down to `link` (fixed joints included)."""
        chain: list[str] = []
        while link in self.parent_joint:
            joint = self.parent_joint[link]
            chain.append(joint)
            link = self.joints[joint].parent
        return chain[::-1]

    def transform_link_to_root(self, link: str, q: dict[str, float] | None = None) -> np.ndarray:
        """Pose of `link` in the root link frame, joints at `q` (unlisted joints at 0)."""
        out = np.eye(4)
        for name in self.path_from_root(link):
            joint = self.joints[name]
            out = out @ joint.transform_child_to_parent @ _motion(joint, (q or {}).get(name, 0.0))
        return out

    def axis_in_root(self, joint: str) -> np.ndarray:
        """Unit axis of a moving joint in the root frame at q = 0."""
        child = self.joints[joint].child
        return self.transform_link_to_root(child)[:3, :3] @ self.joints[joint].axis

    def body_of(self, link: str) -> str:
        """The link that carries `link` rigidly: walk up through fixed joints."""
        while link in self.parent_joint and not self.joints[self.parent_joint[link]].moving:
            link = self.joints[self.parent_joint[link]].parent
        return link

    def rigid_links(self, link: str) -> list[str]:
        """`link` and every link attached to it through fixed joints only, `link` first."""
        out, todo = [], [link]
        while todo:
            current = todo.pop(0)
            out.append(current)
            todo += [self.joints[j].child for j in self.child_joints[current] if not self.joints[j].moving]
        return out


def _motion(joint: Joint, q: float) -> np.ndarray:
    """Transform of the joint's own motion by `q` [rad or m]."""
    import pinocchio as pin

    if joint.type in ("revolute", "continuous"):
        return transform(pin.exp3(joint.axis * q), np.zeros(3))
    if joint.type == "prismatic":
        return transform(np.eye(3), joint.axis * q)
    return np.eye(4)


def _origin(c: _Collector, element: XmlElement, where: str) -> np.ndarray:
    """The `<origin>` of an element as a transform, its numbers checked (identity when absent or wrong)."""
    origin = element.find("origin")
    if origin is None:
        return np.eye(4)
    xyz = c.vector(origin, where + ".origin", "xyz", "0 0 0")
    rpy = c.vector(origin, where + ".origin", "rpy", "0 0 0")
    if not (np.all(np.isfinite(xyz)) and np.all(np.isfinite(rpy))):
        return np.eye(4)
    return transform(rotation_from_rpy(rpy), xyz)


def _floats(element: XmlElement | None, attribute: str, default: str) -> np.ndarray:
    """Numbers of an attribute already validated by `runtime.robot.urdf` (NaN where it found a fault)."""
    text = element.attributes.get(attribute, default) if element is not None else default
    try:
        return np.array([float(x) for x in text.split()])
    except ValueError:
        return np.full(len(text.split()), math.nan)


def _inertial(c: _Collector, link: XmlElement, name: str) -> Inertial | None:
    """A link's inertial. Bodies are checked by `runtime.robot.urdf` (positive mass, positive definite
    inertia, triangle inequality); frames (massless, negligible mass, point masses) only for sense."""
    element = link.find("inertial")
    if element is None:
        return None
    mass_element, inertia_element = element.find("mass"), element.find("inertia")
    mass = float(_floats(mass_element, "value", "nan")[0]) if mass_element is not None else math.nan
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    ixx, ixy, ixz, iyy, iyz, izz = (float(_floats(inertia_element, k, "0")[0]) for k in keys)
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    point_mass = inertia_element is not None and not np.any(tensor)
    if math.isfinite(mass) and (0 <= mass <= FRAME_MASS_KG or (mass > FRAME_MASS_KG and point_mass)):
        if mass == 0 and np.any(tensor):
            c.add(
                inertia_element or element,
                f"link[{name}].inertial.inertia",
                "inertia without mass (mass is 0)",
            )
    else:
        _check_inertial(c, link, name)
    origin = _origin(c, element, f"link[{name}].inertial")
    if not (math.isfinite(mass) and np.all(np.isfinite(tensor))):
        return None
    rotation = origin[:3, :3]
    return Inertial(max(mass, 0.0), origin[:3, 3].copy(), rotation @ tensor @ rotation.T)


def _shape(
    c: _Collector, element: XmlElement, where: str
) -> tuple[str, tuple[float, ...], str | None, tuple[float, float, float]]:
    geometry = element.find("geometry")
    shapes = [child for child in geometry.children] if geometry is not None else []
    if len(shapes) != 1:
        c.add(geometry or element, where, f"expected one shape in <geometry>, found {len(shapes)}")
        return "none", (), None, (1.0, 1.0, 1.0)
    shape = shapes[0]
    here = f"{where}.{shape.tag}"
    if shape.tag == "box":
        size = c.vector(shape, here, "size", "")
        return "box", tuple(float(s) for s in size), None, (1.0, 1.0, 1.0)
    if shape.tag == "cylinder":
        return (
            "cylinder",
            (c.number(shape, here, "radius"), c.number(shape, here, "length")),
            None,
            (1.0, 1.0, 1.0),
        )
    if shape.tag == "sphere":
        return "sphere", (c.number(shape, here, "radius"),), None, (1.0, 1.0, 1.0)
    if shape.tag == "mesh":
        filename = shape.attributes.get("filename", "")
        if not filename:
            c.add(shape, here, "missing attribute 'filename'")
        scale = c.vector(shape, here, "scale", "1 1 1")
        return "mesh", (), filename, (float(scale[0]), float(scale[1]), float(scale[2]))
    c.add(shape, here, f"shape: expected box, cylinder, sphere or mesh, found <{shape.tag}>")
    return "none", (), None, (1.0, 1.0, 1.0)


def _geometries(c: _Collector, link: XmlElement, name: str, role: str) -> tuple[Geometry, ...]:
    out = []
    for index, element in enumerate(link.find_all(role)):
        where = f"link[{name}].{role}[{index}]"
        placement = _origin(c, element, where)
        kind, size, filename, scale = _shape(c, element, where + ".geometry")
        if kind in ("box", "cylinder", "sphere") and not all(s > 0 for s in size):
            c.add(element, where + ".geometry", f"{kind} dimensions must be positive, found {size}")
        if kind != "none":
            out.append(
                Geometry(
                    name, role, index, kind, size, placement, filename, scale, element.line, element.column
                )
            )
    return tuple(out)


def _joint(c: _Collector, element: XmlElement, links: dict[str, XmlElement]) -> Joint | None:
    """A joint, checked by `runtime.robot.urdf` (names, type, ends, origin, axis, limits) and here
    for what that reader does not read (no floating or planar joint inside a robot, `<dynamics>`)."""
    checked = _check_joint(c, element, links)
    if checked is None:
        return None
    where = f"joint[{checked.name}]"
    if checked.type in ("floating", "planar"):
        c.add(element, where, f"a {checked.type} joint inside a robot is not supported")
        return None
    origin = element.find("origin")
    xyz, rpy = _floats(origin, "xyz", "0 0 0"), _floats(origin, "rpy", "0 0 0")
    pose = transform(rotation_from_rpy(rpy), xyz) if np.all(np.isfinite(np.r_[xyz, rpy])) else np.eye(4)
    axis = np.zeros(3)
    damping = friction = None
    if checked.type in MOVING_TYPES:
        axis = _floats(element.find("axis"), "xyz", "1 0 0")
        norm = float(np.linalg.norm(axis)) if axis.shape == (3,) and np.all(np.isfinite(axis)) else 0.0
        axis = axis / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])
        dynamics = element.find("dynamics")
        if dynamics is not None:
            damping = c.number(dynamics, where + ".dynamics", "damping", 0.0)
            friction = c.number(dynamics, where + ".dynamics", "friction", 0.0)
    return Joint(
        checked.name, checked.type, checked.parent, checked.child, pose, axis, checked.lower, checked.upper,
        checked.effort, checked.velocity, damping, friction, element.line, element.column,
    )  # fmt: skip


def read_urdf_tree(path: Path) -> UrdfTree:
    """Read and validate a URDF. Raises `InputError` listing every fault with its line and column."""
    root = parse_xml(path)
    c = _Collector(path)
    if root.tag != "robot":
        raise InputError.single(
            path, f"root element must be <robot>, found <{root.tag}>", root.line, root.column
        )
    elements: dict[str, XmlElement] = {}
    links: dict[str, Link] = {}
    for element in root.find_all("link"):
        name = element.attributes.get("name", "")
        if not name:
            c.add(element, "link", "missing attribute 'name'")
            continue
        if name in elements:
            c.add(element, f"link[{name}]", f"duplicate link name (first at line {elements[name].line})")
            continue
        elements[name] = element
        links[name] = Link(
            name,
            element.line,
            element.column,
            _inertial(c, element, name),
            _geometries(c, element, name, "visual"),
            _geometries(c, element, name, "collision"),
        )
    joints: dict[str, Joint] = {}
    parent_joint: dict[str, str] = {}
    for element in root.find_all("joint"):
        joint = _joint(c, element, elements)
        if joint is None:
            continue
        if joint.name in joints:
            c.add(
                element,
                f"joint[{joint.name}]",
                f"duplicate joint name (first at line {joints[joint.name].line})",
            )
        elif joint.child in parent_joint:
            c.add(
                element,
                f"joint[{joint.name}]",
                f"link '{joint.child}' already has parent joint '{parent_joint[joint.child]}'",
            )
        else:
            joints[joint.name] = joint
            parent_joint[joint.child] = joint.name
    roots = [name for name in links if name not in parent_joint]
    if not c.problems and len(roots) != 1:
        c.add(
            root,
            "robot",
            f"expected one root link, found {len(roots)}: {', '.join(roots) or 'none (a cycle)'}",
        )
    if c.problems:
        raise InputError(c.problems)
    children: dict[str, list[str]] = {name: [] for name in links}
    for joint in joints.values():
        children[joint.parent].append(joint.name)
    reached, todo = set(), [roots[0]]
    while todo:
        current = todo.pop()
        reached.add(current)
        todo += [joints[j].child for j in children[current]]
    if len(reached) != len(links):
        cut = [name for name in links if name not in reached]
        raise InputError.single(path, f"links in a cycle, not below the root '{roots[0]}': {', '.join(cut)}")
    return UrdfTree(
        path,
        root.attributes.get("name", ""),
        links,
        joints,
        roots[0],
        parent_joint,
        {name: tuple(js) for name, js in children.items()},
    )
