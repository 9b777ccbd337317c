"""Small humanoid URDFs written by the tests: any hip order, any number of leg joints, a rotated IMU,
massless frames, box, sphere or mesh feet. Numbers are round so that expected values follow by hand.

The robot: a 10 kg torso box; per leg, links of 0.5 kg; the hip joints at y = ±0.1, z = −0.1 below the
torso origin; thigh 0.3, shank 0.3; the foot link 0.05 above its sole; feet 0.2 × 0.1 × 0.02.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

AXES = {"yaw": "0 0 1", "roll": "1 0 0", "pitch": "0 1 0"}
FOOT = (0.2, 0.1, 0.02)
ANKLE_HEIGHT_M = 0.05


def _body(name: str, mass: float = 0.5, collision: str = "", extra: str = "") -> str:
    i = mass * 0.001
    return (
        f'  <link name="{name}"><inertial><origin xyz="0 0 0"/><mass value="{mass}"/>'
        f'<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>{collision}{extra}</link>\n'
    )


def _joint(name: str, parent: str, child: str, xyz: str, axis: str | None, rpy: str = "0 0 0") -> str:
    kind = "fixed" if axis is None else "revolute"
    text = f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/>'
    if axis is not None:
        text += f'<axis xyz="{axis}"/><limit lower="-1.5" upper="1.5" effort="20" velocity="5"/>'
    return text + "</joint>\n"


def foot_collision(shape: str) -> str:
    """Collision of a foot link whose origin is ANKLE_HEIGHT_M above the sole."""
    x, y, z = FOOT
    centre = f"0.02 0 {-(ANKLE_HEIGHT_M - z / 2)}"
    if shape == "box":
        geometry = f'<box size="{x} {y} {z}"/>'
    elif shape == "sphere":
        geometry = '<sphere radius="0.01"/>'
        centre = f"0.02 0 {-(ANKLE_HEIGHT_M - 0.01)}"
    elif shape.startswith("mesh:"):
        geometry = f'<mesh filename="{shape.removeprefix("mesh:")}" scale="0.001 0.001 0.001"/>'
    else:
        return ""
    return f'<collision><origin xyz="{centre}"/><geometry>{geometry}</geometry></collision>'


def humanoid_urdf(
    hip_order: tuple[str, ...] = ("yaw", "roll", "pitch"),
    lower_leg: tuple[str, ...] = ("pitch", "pitch", "roll"),
    foot: str = "box",
    imu_rpy: str = "0 0 0",
    names: str = "{side}_j{k}",
    arms: bool = True,
) -> str:
    """A URDF text. The leg chain: `hip_order` joints, then `lower_leg` (knee, ankle pitch, ankle roll)."""
    kinds = hip_order + lower_leg
    parts = ['<?xml version="1.0"?>\n<robot name="small">\n', _body("torso", 10.0)]
    parts += [
        '  <link name="imu_frame"/>\n',
        _joint("imu_joint", "torso", "imu_frame", "0 0 0.1", None, imu_rpy),
    ]
    parts += [
        '  <link name="optical"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>\n',
        _joint("optical_joint", "torso", "optical", "0.1 0 0.3", None, "-1.5708 0 -1.5708"),
    ]
    for side, y in (("left", 0.1), ("right", -0.1)):
        parent = "torso"
        drops = [0.0] * len(kinds)
        drops[0] = -0.1
        if len(kinds) >= 4:
            drops[len(hip_order)] = -0.3  # hip → knee
        if len(kinds) >= 5:
            drops[len(hip_order) + 1] = -0.3  # knee → ankle
        for k, kind in enumerate(kinds, start=1):
            link = f"{side}_link{k}"
            last = k == len(kinds)
            collision = foot_collision(foot) if last else ""
            parts.append(_body(link, collision=collision))
            xyz = f"0 {y if k == 1 else 0} {drops[k - 1]}"
            parts.append(_joint(names.format(side=side, k=k), parent, link, xyz, AXES[kind]))
            parent = link
        parts.append(
            '  <link name="'
            + side
            + '_ft"><inertial><mass value="0.2"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>\n'
        )
        parts.append(_joint(f"{side}_ft_joint", parent, f"{side}_ft", "0 0 -0.02", None))
    if arms:
        for side, y in (("left", 0.2), ("right", -0.2)):
            parts.append(_body(f"{side}_arm", 1.0))
            parts.append(_joint(f"{side}_shoulder", "torso", f"{side}_arm", f"0 {y} 0.3", AXES["pitch"]))
    parts.append("</robot>\n")
    return "".join(parts)


def line_of(text: str, needle: str) -> int:
    """1-based number of the first line of `text` holding `needle`."""
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def write(folder: Path, text: str, name: str = "small.urdf") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(text)
    return path


def box_stl(size_mm: tuple[float, float, float], centre_mm: tuple[float, float, float] = (0, 0, 0)) -> bytes:
    """A closed, outward-oriented binary STL box."""
    half = np.asarray(size_mm) / 2
    c = np.asarray(centre_mm, dtype=float)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half + c
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    triangles = []
    for a, b, d, e in quads:
        triangles += [(a, b, d), (a, d, e)]
    body = b""
    for t in triangles:
        p = corners[list(t)]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        n /= np.linalg.norm(n)
        body += struct.pack("<12fH", *n, *p.ravel(), 0)
    return b"box".ljust(80) + struct.pack("<I", len(triangles)) + body
