"""The real rerun viewer, headless, driven from Python: start it, open a recording, wait until it is
loaded, move the time cursor, take screenshots and read its state (views and their error reports).

The viewer renders with Vulkan; without a GPU it needs Mesa's software driver (lavapipe, Debian's
`mesa-vulkan-drivers`), which `ensure_software_vulkan` installs with apt-get when missing (as root,
as CI runs), like the report test installs chromium. The viewer listens on loopback only, on a free
port, and is ended by its process id."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.system_packages import apt_install

LAVAPIPE_ICDS = (Path("/usr/share/vulkan/icd.d"), "lvp_icd")
INSTALL_TIMEOUT_S = 900
START_TIMEOUT_S = 60
LOAD_TIMEOUT_S = 60
WINDOW = (1600, 1000)
"""Viewer window [logical points]; its screenshots have this many pixels."""


def ensure_software_vulkan() -> None:
    """Mesa's software Vulkan driver: used when installed, else installed with apt-get (needs root)."""
    folder, stem = LAVAPIPE_ICDS
    if folder.is_dir() and any(path.name.startswith(stem) for path in folder.iterdir()):
        return
    apt_install("mesa-vulkan-drivers", INSTALL_TIMEOUT_S)


def viewer_binary() -> Path:
    """The viewer executable of the installed rerun-sdk (not its Python launcher, so that its process
    id is the viewer's)."""
    import rerun_cli

    binary = Path(rerun_cli.__file__).parent / "rerun"
    assert binary.is_file(), f"no rerun viewer binary at {binary}"
    return binary


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@dataclass
class Loaded:
    """A recording open in the viewer: its store id and how long it took to load [s]."""

    store_id: str
    load_s: float


class HeadlessViewer:
    """One headless viewer process on 127.0.0.1 and a client to it."""

    def __init__(self, log: Path) -> None:
        self.port = free_port()
        self.runtime_dir = Path(tempfile.mkdtemp(prefix="rerun-xdg-"))
        self.runtime_dir.chmod(0o700)
        width, height = WINDOW
        self.log = log
        self.process = subprocess.Popen(
            [
                str(viewer_binary()),
                "--headless",
                "--renderer",
                "vulkan",
                "--window-size",
                f"{width}x{height}",
                "--bind",
                "127.0.0.1",
                "--port",
                str(self.port),
                "--hide-welcome-screen",
            ],
            stdout=log.open("wb"),
            stderr=subprocess.STDOUT,
            env={**os.environ, "XDG_RUNTIME_DIR": str(self.runtime_dir), "RERUN_APP_ONLY": "true"},
        )
        self.client: Any = None

    def wait_until_ready(self) -> None:
        """Connect once the viewer answers (it takes a few seconds to start)."""
        from rerun.experimental import ViewerClient

        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            if self.process.poll() is not None:
                pytest.fail(f"the rerun viewer exited ({self.process.returncode}):\n{self.log_tail()}")
            try:
                client = ViewerClient.connect(f"rerun+http://127.0.0.1:{self.port}/proxy")
                client.get_state()
                self.client = client
                return
            except ConnectionError as error:  # not listening yet: retry until the deadline
                if time.monotonic() > deadline:
                    pytest.fail(
                        f"the rerun viewer did not answer in {START_TIMEOUT_S} s ({error}):\n{self.log_tail()}"
                    )
                time.sleep(0.25)

    def log_tail(self) -> str:
        return self.log.read_text(errors="replace")[-3000:] if self.log.exists() else ""

    def quit(self) -> None:
        """End the viewer process (this one, by its id) and wait for it."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=20)
        shutil.rmtree(self.runtime_dir, ignore_errors=True)

    # ---- recordings -------------------------------------------------------------------------
    def open(self, path: Path) -> Loaded:
        """Open a recording file (as `rerun FILE` does) and wait until the viewer has loaded it."""
        started = time.perf_counter()
        opened = self.client.open(str(path.resolve()))
        assert opened.store_ids, f"the viewer opened no recording from {path}"
        store_id = next(s for s in opened.store_ids if s.startswith("Recording:"))
        deadline = time.monotonic() + LOAD_TIMEOUT_S
        while True:
            state = self.client.get_state()
            recording = next((r for r in state.recordings if r.store_id == store_id), None)
            if not state.loading and recording is not None and recording.timelines:
                loaded = Loaded(store_id, time.perf_counter() - started)
                self.client.set_time(play_state="paused")
                return loaded
            assert time.monotonic() < deadline, f"{path} still loading after {LOAD_TIMEOUT_S} s"
            time.sleep(0.1)

    def close_all(self) -> None:
        if self.client.get_state().recordings:
            self.client.close("all")

    def views(self) -> list[Any]:
        return list(self.client.get_state().views)

    def view(self, name: str) -> Any:
        found = [v for v in self.views() if v.name == name]
        assert len(found) == 1, f"{len(found)} views named {name!r}: {[v.name for v in self.views()]}"
        return found[0]

    def errors(self) -> dict[str, list[str]]:
        """Every visible view's error reports, by view name."""
        return {
            f"{v.name} ({v.origin})": [r.summary for r in v.reports if r.severity == "error"]
            for v in self.views()
            if v.visible and any(r.severity == "error" for r in v.reports)
        }

    def tab_names(self) -> list[str]:
        """The names of the tabs of the recording's layout (its `Tabs` container)."""
        blueprint = self.client.get_blueprint(of="recording").blueprint
        names = []
        for tabs in _tab_containers(blueprint):
            names += [_container_name(blueprint, tab) for tab in tabs["contents"]]
        return names

    def show_tab(self, name: str) -> None:
        """Make the tab called `name` the active one (as a click on it would)."""
        blueprint = self.client.get_blueprint(of="recording").blueprint
        for tabs in _tab_containers(blueprint):
            for tab in tabs["contents"]:
                if _container_name(blueprint, tab) == name:
                    tabs["active_tab"] = tab
                    self.client.set_blueprint(blueprint, of="recording")
                    return
        raise AssertionError(f"no tab named {name!r} in the layout")

    def set_time(self, timeline: str, time_s: float) -> None:
        self.client.set_time(timeline, duration=time_s, play_state="paused")

    def screenshot(self, view_id: str | None = None) -> np.ndarray:
        """(h, w, 3) RGB screenshot [0, 1] of the whole viewer or of one view."""
        import matplotlib.image

        png = self.client.take_screenshot(view_id)
        return np.asarray(matplotlib.image.imread(io.BytesIO(png), format="png"))[..., :3]

    def settled_screenshot(
        self, view_id: str | None = None, timeout_s: float = 30.0
    ) -> tuple[np.ndarray, float]:
        """A screenshot once two in a row are the same (the frame no longer changes as data arrives),
        and when [s, since the call] the first of the two was taken."""
        started = time.perf_counter()
        previous, previous_s = self.screenshot(view_id), 0.0
        while True:
            taken_s = time.perf_counter() - started
            current = self.screenshot(view_id)
            if current.shape == previous.shape and np.array_equal(current, previous):
                return current, previous_s
            assert taken_s < timeout_s, f"the view kept changing for {timeout_s} s"
            previous, previous_s = current, taken_s


def _tab_containers(blueprint: dict[str, Any]) -> list[dict[str, Any]]:
    """The `ContainerBlueprint` of every Tabs container (as `get_blueprint` gives them, to edit in place)."""
    containers = [value.get("ContainerBlueprint", {}) for value in blueprint.values()]
    return [c for c in containers if c.get("container_kind") == "Tabs"]


def _container_name(blueprint: dict[str, Any], path: str) -> str:
    entry = blueprint.get(path, {})
    part = entry.get("ContainerBlueprint") or entry.get("ViewBlueprint") or {}
    return str(part.get("display_name", ""))


@contextlib.contextmanager
def headless_viewer(log: Path) -> Iterator[HeadlessViewer]:
    ensure_software_vulkan()
    viewer = HeadlessViewer(log)
    try:
        viewer.wait_until_ready()
        yield viewer
    finally:
        viewer.quit()


def save_png(pixels: np.ndarray, path: Path) -> None:
    import matplotlib.image

    path.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(path, np.clip(pixels, 0.0, 1.0))
