"""Where a recording goes: a file, a spawned viewer, or both; whether a display exists."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import rerun as rr


GAIT_APP_ID = "gaitlab_gait"
PLAYBACK_APP_ID = "gaitlab_playback"
EPISODE_APP_ID = "gaitlab_episode"
"""One application id per kind of recording: the viewer keeps one layout per application id, so a
gait view and a playback opened in the same viewer each get their own."""


def display_available() -> bool:
    """Whether a viewer window can open ($DISPLAY or $WAYLAND_DISPLAY set)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def default_recording_path(source: Path) -> Path:
    """`walk_forward.yaml` or `walk_forward.table.npz` → `walk_forward.rrd` in the current folder."""
    return Path(source.name.split(".")[0] + ".rrd")


def spawn_viewer() -> bool:
    """Start a rerun viewer (the `rerun` next to this Python first, else the one on PATH); False,
    with a note on stderr, when it cannot start."""
    import rerun as rr

    beside = Path(sys.executable).parent / "rerun"
    try:
        rr.spawn(connect=False, executable_path=str(beside) if beside.exists() else None)
    except Exception as error:  # a missing or broken viewer binary: record to a file instead
        print(
            f"gaitlab: note: could not start the rerun viewer ({error}); writing a file instead",
            file=sys.stderr,
        )
        return False
    return True


def open_recording(
    app_id: str,
    name: str,
    properties: dict[str, str | float],
    out: Path | None,
    viewer: bool,
    blueprint: Any,
) -> rr.RecordingStream:
    """A recording stream to the spawned viewer and/or the file `out`, with its name and properties
    (shown in the viewer's recording panel) and `blueprint` sent as the active and default layout.

    Only the recording's own timelines are kept (no `log_time`: the wall clock of logging says
    nothing about a gait, and would make the viewer report the logging's duration)."""
    import rerun as rr

    rec = rr.RecordingStream(app_id)
    rec.set_log_time_enabled(False)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
    sinks: list[Any] = [rr.GrpcSink()] if viewer else []
    if out is not None:
        sinks.append(rr.FileSink(out))
    rec.set_sinks(*sinks)
    rec.send_blueprint(blueprint, make_active=True, make_default=True)
    rec.send_recording_name(name)
    rec.send_property("gaitlab", rr.AnyValues(drop_untyped_nones=True, **properties))
    return rec


def close_recording(rec: rr.RecordingStream, viewer: bool) -> None:
    rec.flush()
    if not viewer:
        rec.disconnect()
