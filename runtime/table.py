"""Joint tables: the contract between the offline toolchain and the runtime (docs/joint-tables.md).

A table is a zip archive of `.npy` arrays (what `numpy.load` reads, no pickle) plus `metadata`, the
UTF-8 bytes of a JSON object. Writing is deterministic (fixed zip timestamps, sorted entries) so the
same gait gives byte-identical files. Joint arrays are in the robot's joint order (`joint_names`).
Version 2 adds the planned motion's inverse dynamics and each sole's contact force and centre of
pressure to version 1's columns; both versions are read.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from runtime.errors import InputError

FORMAT_NAME = "gaitlab-joint-table"
FORMAT_VERSION = 2
READABLE_VERSIONS = (1, 2)
SUFFIX = ".table.npz"

COLUMNS: dict[str, tuple[str, str]] = {
    "time_s": ("float64 (n,)", "time from the start of the gait [s]"),
    "phase_index": ("int32 (n,)", "index into metadata.phases"),
    "stance_is_left": ("bool (n,)", "stance foot is the left one"),
    "contact_left": ("bool (n,)", "left foot on the ground"),
    "contact_right": ("bool (n,)", "right foot on the ground"),
    "alpha": (
        "float64 (n,)",
        "gravity-compensation blend α = d_L/(d_L + d_R), 1 with the CoM over the right foot",
    ),
    "q_desired_rad": ("float64 (n, nq)", "desired joint angles [rad]"),
    "qd_desired_rad_s": ("float64 (n, nq)", "desired joint velocities [rad/s]"),
    "tau_gravity_Nm": (
        "float64 (n, nq)",
        "gravity-compensation feed-forward α G_R(q_d) + (1 − α) G_L(q_d) [N·m]",
    ),
    "position_com_in_world_m": ("float64 (n, 3)", "CoM of q_d in the gait's world frame [m]"),
    "position_zmp_in_world_m": (
        "float64 (n, 2)",
        "ZMP on the ground from full dynamics at the gait's timing [m]",
    ),
    "static_margin_m": (
        "float64 (n,)",
        "signed distance of the CoM's ground projection inside the support polygon [m]",
    ),
    "zmp_margin_m": ("float64 (n,)", "signed distance of the ZMP inside the support polygon [m]"),
    "transform_left_sole_to_world": ("float64 (n, 4, 4)", "left sole pose in the world frame"),
    "transform_right_sole_to_world": ("float64 (n, 4, 4)", "right sole pose in the world frame"),
    "tau_feedforward_Nm": (
        "float64 (n, nq)",
        "inverse dynamics of the planned motion with its contact (the per-sole wrench below), armature "
        "and viscous gearbox friction: τ(q_d, q̇_d, q̈_d) + d q̇_d [N·m] (version 2)",
    ),
    "force_left_in_world_N": (
        "float64 (n, 3)",
        "planned force of the ground on the left sole, world axes [N]; zero while it swings (version 2)",
    ),
    "force_right_in_world_N": ("float64 (n, 3)", "the same for the right sole [N] (version 2)"),
    "cop_left_in_world_m": (
        "float64 (n, 3)",
        "planned centre of pressure of the left sole on the ground [m]; under the sole centre while it "
        "swings (version 2)",
    ),
    "cop_right_in_world_m": ("float64 (n, 3)", "the same for the right sole [m] (version 2)"),
}
"""Every array of a table (the newest version): dtype and shape, and meaning with units."""
VERSION_2_COLUMNS = (
    "tau_feedforward_Nm",
    "force_left_in_world_N",
    "force_right_in_world_N",
    "cop_left_in_world_m",
    "cop_right_in_world_m",
)
"""The columns version 2 added; a version-1 table has the others."""


def columns_of(version: int) -> dict[str, tuple[str, str]]:
    """The arrays a table of format `version` holds (one of `READABLE_VERSIONS`)."""
    if version >= 2:
        return COLUMNS
    return {name: kind for name, kind in COLUMNS.items() if name not in VERSION_2_COLUMNS}


_DTYPES = {"float64": np.float64, "int32": np.int32, "bool": np.bool_}
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)
COMPRESSION = zipfile.ZIP_STORED
"""Entries are stored uncompressed: deflate (even at level 1) made writing a 10 s table 40x slower
(~130 ms vs ~3 ms) for a file 4x smaller (3 MB vs 13 MB)."""


@dataclass(frozen=True)
class JointTable:
    """A joint table in memory: `arrays` keyed as `COLUMNS`, and its metadata (see docs/joint-tables.md)."""

    arrays: dict[str, np.ndarray]
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self.metadata["joint_names"])

    @property
    def rate_hz(self) -> float:
        return float(self.metadata["rate_hz"])

    @property
    def format_version(self) -> int:
        """The table's format version (a table built in memory: the newest)."""
        return int(self.metadata.get("format_version", FORMAT_VERSION))

    @property
    def has_inverse_dynamics(self) -> bool:
        """Whether the table holds `tau_feedforward_Nm` (version 2)."""
        return "tau_feedforward_Nm" in self.arrays

    def __len__(self) -> int:
        return len(self.arrays["time_s"])


def encode_table(table: JointTable) -> bytes:
    """The bytes of a table file (deterministic) of the table's format version: the newest unless its
    metadata says older (tests of the reader, which must keep reading what robots still carry)."""
    buffer = io.BytesIO()
    version = table.format_version
    columns = columns_of(version)
    with zipfile.ZipFile(buffer, "w", compression=COMPRESSION) as archive:
        for name in sorted(columns):
            array: np.ndarray = np.ascontiguousarray(
                table.arrays[name], dtype=_DTYPES[columns[name][0].split()[0]]
            )
            entry = io.BytesIO()
            np.lib.format.write_array(entry, array, allow_pickle=False)
            archive.writestr(zipfile.ZipInfo(f"{name}.npy", _ZIP_DATE), entry.getvalue(), COMPRESSION)
        metadata = dict(table.metadata, format=FORMAT_NAME, format_version=version)
        text = json.dumps(metadata, indent=1, sort_keys=True, allow_nan=False).encode()
        entry = io.BytesIO()
        np.lib.format.write_array(entry, np.frombuffer(text, dtype=np.uint8), allow_pickle=False)
        archive.writestr(zipfile.ZipInfo("metadata.npy", _ZIP_DATE), entry.getvalue(), COMPRESSION)
    return buffer.getvalue()


def read_table(path: Path | str) -> JointTable:
    """Read a table (format version 1 or 2) with numpy alone; refuses another format, a newer version,
    or missing/malformed arrays."""
    path = Path(path)
    if path.is_file() and not zipfile.is_zipfile(path):
        raise InputError.single(
            path, "not a joint table: not a zip archive (tables are .npz files from `gaitlab export`)"
        )
    try:
        with np.load(path, allow_pickle=False) as archive:
            contents = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise InputError.single(path, f"not a joint table: {error}") from None
    if "metadata" not in contents:
        raise InputError.single(path, "not a joint table: no metadata")
    try:
        metadata = json.loads(contents.pop("metadata").tobytes().decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise InputError.single(path, f"metadata is not JSON: {error}") from None
    if metadata.get("format") != FORMAT_NAME:
        raise InputError.single(path, f"format: expected '{FORMAT_NAME}', found {metadata.get('format')!r}")
    version = metadata.get("format_version")
    if isinstance(version, bool) or version not in READABLE_VERSIONS:
        raise InputError.single(
            path,
            f"format_version: this runtime reads versions {', '.join(map(str, READABLE_VERSIONS))}, "
            f"found {version!r}",
        )
    columns = columns_of(version)
    missing = sorted(set(columns) - set(contents))
    if missing:
        raise InputError.single(path, f"missing arrays: {', '.join(missing)}")
    n = len(contents["time_s"])
    nq = len(metadata.get("joint_names", []))
    for name, (kind, _) in columns.items():
        dtype, shape_text = kind.split(maxsplit=1)
        expected = tuple(
            n if s == "n" else nq if s == "nq" else int(s)
            for s in shape_text.strip("(,)").replace(" ", "").split(",")
            if s
        )
        array = contents[name]
        if array.dtype != _DTYPES[dtype] or array.shape != expected:
            raise InputError.single(
                path, f"{name}: expected {dtype} {expected}, found {array.dtype} {array.shape}"
            )
    return JointTable(contents, metadata)
