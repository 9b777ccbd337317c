"""Write Kestrel's URDF and its STL meshes from the numbers below (README.md says where each comes from).

    python robots/kestrel/generate.py            # rewrites kestrel.urdf and meshes/*.stl beside this file
    python robots/kestrel/generate.py --out DIR  # writes them into DIR instead

The output is deterministic: the same numbers give the same bytes (a test regenerates it and
compares). Lengths [m] (the meshes are written in millimetres, as CAD exports them, and the URDF
scales them by 0.001), masses [kg], angles [rad], efforts [N·m], speeds [rad/s].

Every link body is a uniform solid "rounded box" (a box whose vertical edges are rounded in plan
view): its inertia is taken as that of the solid box of the same outer size (the rounding changes
it by under 2 %), which is positive definite and satisfies the triangle inequality by construction.
"""

from __future__ import annotations

import argparse
import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MM_PER_M = 1000.0
PACKAGE = "kestrel_description"
HALF_PI = math.pi / 2

# Actuators, values at 14.8 V (4S LiPo), as the ROBOTIS e-Manual gives them and as the Wolfgang-OP
# URDF (bit-bots) carries them: stall torque [N·m], no-load speed [rad/s].
MX106 = (10.0, 5.76)  # Dynamixel MX-106: 10.0 N·m, 55 rpm
XH540_W270 = (12.9, 3.87)  # Dynamixel XH540-W270: 12.9 N·m, 37 rpm
MX64 = (7.3, 8.17)  # Dynamixel MX-64: 7.3 N·m, 78 rpm
# Viscous damping and Coulomb friction of a Dynamixel joint, as MuJoCo Menagerie's robotis_op3 model
# identified them for its XM430 servos.
SERVO_DAMPING_NMS_PER_RAD = 1.084
SERVO_FRICTION_NM = 0.03


@dataclass(frozen=True)
class Body:
    """A link body: a rounded box of outer size (x, y, z) [m], centred (and with its CoM) at `centre`."""

    mesh: str
    mass_kg: float
    size_m: tuple[float, float, float]
    centre_m: tuple[float, float, float]
    corner_radius_m: float = 0.006

    def inertia(self) -> tuple[float, float, float]:
        """Principal moments (ixx, iyy, izz) of the solid box [kg·m²]."""
        x, y, z = self.size_m
        m = self.mass_kg / 12.0
        return m * (y * y + z * z), m * (x * x + z * z), m * (x * x + y * y)


# The body of every link (both sides share the symmetric shapes).
BODIES = {
    "pelvis": Body("pelvis", 1.20, (0.10, 0.14, 0.08), (0.0, 0.0, 0.0), 0.015),
    "chest": Body("chest", 1.90, (0.10, 0.16, 0.20), (-0.005, 0.0, 0.10), 0.02),
    "neck": Body("neck", 0.10, (0.03, 0.04, 0.04), (0.0, 0.0, 0.02), 0.005),
    "head": Body("head", 0.40, (0.09, 0.10, 0.085), (0.01, 0.0, 0.0425), 0.02),
    "hip_bracket": Body("hip_bracket", 0.20, (0.05, 0.04, 0.05), (0.0, 0.0, -0.02)),
    "hip_block": Body("hip_block", 0.20, (0.045, 0.05, 0.05), (0.0, 0.0, -0.02)),
    "thigh": Body("thigh", 0.55, (0.06, 0.06, 0.17), (0.0, 0.0, -0.085), 0.012),
    "shin": Body("shin", 0.35, (0.05, 0.05, 0.20), (0.0, 0.0, -0.10), 0.01),
    "ankle_block": Body("ankle_block", 0.20, (0.04, 0.05, 0.04), (0.0, 0.0, 0.0)),
    "foot": Body("foot", 0.25, (0.16, 0.09, 0.02), (0.015, 0.0, -0.03), 0.012),
    "shoulder": Body("shoulder", 0.08, (0.03, 0.03, 0.03), (0.0, 0.0, 0.0), 0.004),
    "upper_arm": Body("upper_arm", 0.20, (0.04, 0.04, 0.12), (0.0, 0.0, -0.06), 0.008),
    "forearm": Body("forearm", 0.15, (0.035, 0.035, 0.13), (0.0, 0.0, -0.065), 0.008),
}
FOOT_COLLISION = "foot_collision"
"""The foot's collision mesh: the foot body itself (flat sole 0.04 m below the ankle axes)."""


@dataclass(frozen=True)
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    axis: tuple[int, int, int] | None = None
    lower: float = 0.0
    upper: float = 0.0
    drive: tuple[float, float] = MX106
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


def _legs() -> list[tuple[str, str, Joint]]:
    """(side, body, joint) for both legs: hip pitch → hip roll → hip yaw → knee → ankle pitch → ankle roll."""
    out = []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        # Outward roll is positive on the left, negative on the right; yaw likewise (toes out).
        out_lo, out_hi = (-0.4, 0.8) if sign > 0 else (-0.8, 0.4)
        chain = [
            (
                "hip_bracket",
                Joint(
                    f"leg_{side}1",
                    "pelvis",
                    f"hip_bracket_{side}",
                    (0.0, sign * 0.05, -0.055),
                    (0, 1, 0),
                    -2.2,
                    1.0,
                ),
            ),
            (
                "hip_block",
                Joint(
                    f"leg_{side}2",
                    f"hip_bracket_{side}",
                    f"hip_block_{side}",
                    (0.0, 0.0, -0.035),
                    (1, 0, 0),
                    out_lo,
                    out_hi,
                ),
            ),
            (
                "thigh",
                Joint(
                    f"leg_{side}3",
                    f"hip_block_{side}",
                    f"thigh_{side}",
                    (0.0, 0.0, -0.035),
                    (0, 0, 1),
                    out_lo,
                    out_hi,
                ),
            ),
            (
                "shin",
                Joint(
                    f"leg_{side}4",
                    f"thigh_{side}",
                    f"shin_{side}",
                    (0.0, 0.0, -0.17),
                    (0, 1, 0),
                    0.0,
                    2.4,
                    XH540_W270,
                ),
            ),
            (
                "ankle_block",
                Joint(
                    f"leg_{side}5",
                    f"shin_{side}",
                    f"ankle_block_{side}",
                    (0.0, 0.0, -0.20),
                    (0, 1, 0),
                    -1.2,
                    1.0,
                ),
            ),
            (
                "foot",
                Joint(
                    f"leg_{side}6",
                    f"ankle_block_{side}",
                    f"foot_{side}",
                    (0.0, 0.0, 0.0),
                    (1, 0, 0),
                    -0.6,
                    0.6,
                ),
            ),
        ]
        out += [(side, body, joint) for body, joint in chain]
    return out


def _arms() -> list[tuple[str, str, Joint]]:
    out = []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        out_lo, out_hi = (-0.2, 1.6) if sign > 0 else (-1.6, 0.2)
        chain = [
            (
                "shoulder",
                Joint(
                    f"arm_{side}1",
                    "chest",
                    f"shoulder_{side}",
                    (0.0, sign * 0.095, 0.17),
                    (0, 1, 0),
                    -3.1,
                    3.1,
                    MX64,
                ),
            ),
            (
                "upper_arm",
                Joint(
                    f"arm_{side}2",
                    f"shoulder_{side}",
                    f"upper_arm_{side}",
                    (0.0, sign * 0.03, 0.0),
                    (1, 0, 0),
                    out_lo,
                    out_hi,
                    MX64,
                ),
            ),
            (
                "forearm",
                Joint(
                    f"arm_{side}3",
                    f"upper_arm_{side}",
                    f"forearm_{side}",
                    (0.0, 0.0, -0.12),
                    (0, 1, 0),
                    -2.3,
                    0.0,
                    MX64,
                ),
            ),
        ]
        out += [(side, body, joint) for body, joint in chain]
    return out


TRUNK = [
    ("chest", Joint("waist", "pelvis", "chest", (0.0, 0.0, 0.05), (0, 0, 1), -1.0, 1.0)),
    ("neck", Joint("head_pan", "chest", "neck", (0.0, 0.0, 0.21), (0, 0, 1), -2.0, 2.0, MX64)),
    ("head", Joint("head_tilt", "neck", "head", (0.0, 0.0, 0.04), (0, 1, 0), -0.6, 1.2, MX64)),
]

# Frames (fixed joints to links without mass): the IMU is mounted upside down and turned 90°
# under the pelvis top plate; the camera has its body frame and its optical frame (z forward,
# x right, y down, REP 103); each foot has the frame of its 6-axis force/torque sensor.
FRAMES = [
    Joint("base_joint", "base_link", "pelvis", (0.0, 0.0, 0.0)),
    Joint("imu_joint", "pelvis", "imu_link", (-0.02, 0.0, 0.03), rpy=(math.pi, 0.0, HALF_PI)),
    Joint("camera_joint", "head", "camera_link", (0.045, 0.0, 0.05)),
    Joint(
        "camera_optical_joint",
        "camera_link",
        "camera_optical_frame",
        (0.0, 0.0, 0.0),
        rpy=(-HALF_PI, 0.0, -HALF_PI),
    ),
    Joint("ft_l_joint", "foot_l", "ft_sensor_l", (0.0, 0.0, -0.018)),
    Joint("ft_r_joint", "foot_r", "ft_sensor_r", (0.0, 0.0, -0.018)),
]
IMU_MASS_KG = 0.005
"""The IMU board: a point mass (mass without rotational inertia), as CAD exports small parts."""


def rounded_box(size_m: tuple[float, float, float], radius_m: float, segments: int = 4) -> np.ndarray:
    """Closed, outward-oriented triangles (n, 3, 3) [mm] of a box with rounded vertical edges, centred at 0."""
    hx, hy, hz = (s * MM_PER_M / 2 for s in size_m)
    r = min(radius_m * MM_PER_M, hx, hy)
    outline = []
    for cx, cy, start in (
        (hx - r, hy - r, 0.0),
        (-hx + r, hy - r, HALF_PI),
        (-hx + r, -hy + r, math.pi),
        (hx - r, -hy + r, 1.5 * math.pi),
    ):
        for k in range(segments + 1):
            angle = start + HALF_PI * k / segments
            outline.append((cx + r * math.cos(angle), cy + r * math.sin(angle)))
    ring = np.array(outline)  # counter-clockwise seen from above
    n = len(ring)
    top = np.column_stack([ring, np.full(n, hz)])
    bottom = np.column_stack([ring, np.full(n, -hz)])
    triangles = []
    for i in range(n):
        j = (i + 1) % n
        triangles.append((bottom[i], bottom[j], top[j]))
        triangles.append((bottom[i], top[j], top[i]))
        triangles.append(((0.0, 0.0, hz), top[i], top[j]))
        triangles.append(((0.0, 0.0, -hz), bottom[j], bottom[i]))
    return np.array(triangles, dtype=float)


def binary_stl(triangles: np.ndarray, name: str) -> bytes:
    """Binary STL of triangles (n, 3, 3), normals from the right-hand rule."""
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    header = f"kestrel {name}, mm, generated by robots/kestrel/generate.py".encode().ljust(80, b" ")
    body = b"".join(
        struct.pack("<12fH", *normal, *triangle.ravel(), 0)
        for normal, triangle in zip(normals, triangles, strict=True)
    )
    return header + struct.pack("<I", len(triangles)) + body


def _f(value: float) -> str:
    text = f"{value:.6g}"
    return "0" if text == "-0" else text


def _v(values: tuple[float, ...]) -> str:
    return " ".join(_f(v) for v in values)


def _angles(values: tuple[float, ...]) -> str:
    """Angles with 10 significant digits, so that π/2 and π stay right to 1e-10."""
    return " ".join("0" if v == 0 else f"{v:.10g}" for v in values)


def _mesh(name: str) -> str:
    return f'<mesh filename="package://{PACKAGE}/meshes/{name}.stl" scale="0.001 0.001 0.001"/>'


def _link(name: str, body: Body, collision_mesh: str | None = None) -> str:
    ixx, iyy, izz = body.inertia()
    collision = _mesh(collision_mesh) if collision_mesh else f'<box size="{_v(body.size_m)}"/>'
    return f"""  <link name="{name}">
    <inertial>
      <origin xyz="{_v(body.centre_m)}" rpy="0 0 0"/>
      <mass value="{_f(body.mass_kg)}"/>
      <inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(iyy)}" iyz="0" izz="{_f(izz)}"/>
    </inertial>
    <visual>
      <origin xyz="{_v(body.centre_m)}" rpy="0 0 0"/>
      <geometry>{_mesh(body.mesh)}</geometry>
      <material name="kestrel_grey"/>
    </visual>
    <collision>
      <origin xyz="{_v(body.centre_m)}" rpy="0 0 0"/>
      <geometry>{collision}</geometry>
    </collision>
  </link>
"""


def _frame_link(name: str, mass_kg: float) -> str:
    """A frame link with an explicit `<inertial>`: mass 0 (or a point mass) and zero inertia."""
    return f"""  <link name="{name}">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{_f(mass_kg)}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
"""


def _joint(joint: Joint) -> str:
    kind = "fixed" if joint.axis is None else "revolute"
    text = f"""  <joint name="{joint.name}" type="{kind}">
    <origin xyz="{_v(joint.xyz)}" rpy="{_angles(joint.rpy)}"/>
    <parent link="{joint.parent}"/>
    <child link="{joint.child}"/>
"""
    if joint.axis is not None:
        effort, velocity = joint.drive
        text += f"""    <axis xyz="{_v(joint.axis)}"/>
    <limit lower="{_f(joint.lower)}" upper="{_f(joint.upper)}" effort="{_f(effort)}" velocity="{_f(velocity)}"/>
    <dynamics damping="{_f(SERVO_DAMPING_NMS_PER_RAD)}" friction="{_f(SERVO_FRICTION_NM)}"/>
"""
    return text + "  </joint>\n"


def urdf_text() -> str:
    """The whole URDF."""
    parts = [
        '<?xml version="1.0"?>\n',
        "<!-- Kestrel, a kid-size humanoid (0.92 m, 8 kg). Generated by generate.py; README.md says how\n",
        "     every number was derived. Meshes in mm (scale 0.001), found as package://kestrel_description. -->\n",
        '<robot name="kestrel">\n',
        '  <material name="kestrel_grey"><color rgba="0.55 0.57 0.6 1"/></material>\n',
        '  <link name="base_link"/>\n',
        _joint(FRAMES[0]),
        _link("pelvis", BODIES["pelvis"]),
        _frame_link("imu_link", IMU_MASS_KG),
        _joint(FRAMES[1]),
    ]
    for body, joint in TRUNK:
        parts += [_link(joint.child, BODIES[body]), _joint(joint)]
    parts += ['  <link name="camera_link"/>\n', _joint(FRAMES[2])]
    parts += [_frame_link("camera_optical_frame", 0.0), _joint(FRAMES[3])]
    for side, body, joint in _legs():
        collision = FOOT_COLLISION if body == "foot" else None
        parts += [_link(joint.child, BODIES[body], collision), _joint(joint)]
        if body == "foot":
            frame = FRAMES[4] if side == "l" else FRAMES[5]
            parts += [_frame_link(frame.child, 0.0), _joint(frame)]
    for _side, body, joint in _arms():
        parts += [_link(joint.child, BODIES[body]), _joint(joint)]
    parts.append("</robot>\n")
    return "".join(parts)


def meshes() -> dict[str, bytes]:
    """File name → binary STL of every mesh."""
    out = {
        f"{b.mesh}.stl": binary_stl(rounded_box(b.size_m, b.corner_radius_m), b.mesh) for b in BODIES.values()
    }
    foot = BODIES["foot"]
    out[f"{FOOT_COLLISION}.stl"] = binary_stl(
        rounded_box(foot.size_m, foot.corner_radius_m, 6), FOOT_COLLISION
    )
    return out


def write(folder: Path) -> None:
    """Write kestrel.urdf and meshes/*.stl into `folder`."""
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    (folder / "kestrel.urdf").write_text(urdf_text())
    for name, data in meshes().items():
        (folder / "meshes" / name).write_bytes(data)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    write(parser.parse_args().out)
