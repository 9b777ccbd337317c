"""Shared fixtures: the shipped robot, and a scratch copy of a robot folder to break."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from filelock import FileLock

from runtime.robot.model import Robot, load_robot
from tests.paths import REPOSITORY, ROBOTS
from tests.rendering import run_gaitlab


@pytest.fixture(scope="session")
def tulip() -> Robot:
    return load_robot("tulip")


@pytest.fixture
def robot_copy(tmp_path: Path) -> Path:
    """A writable copy of robots/tulip/ to inject faults into."""
    folder = tmp_path / "tulip"
    shutil.copytree(ROBOTS / "tulip", folder)
    return folder


def built_once(factory: pytest.TempPathFactory, name: str, build: Callable[[Path], None]) -> Path:
    """Folder `name`, filled by `build` once per test run: under `pytest -n` the first worker that
    asks builds it and the others wait for it and share it (read-only)."""
    root = factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # the run's folder, shared by its workers
    folder, done = root / name, root / f"{name}.done"
    with FileLock(root / f"{name}.lock"):
        if not done.exists():
            shutil.rmtree(folder, ignore_errors=True)  # left by a build that failed part-way
            folder.mkdir()
            build(folder)
            done.touch()
    return folder


def _export_shipped(out: Path) -> None:
    from gaitlab.export import ExportResult, export_all, gait_files

    results = export_all(gait_files([REPOSITORY / "gaits" / "tulip"]), out, ("npz",), jobs=2)
    assert all(isinstance(r, ExportResult) and r.report.passed for r in results)


@pytest.fixture(scope="session")
def exported_tables(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every shipped gait of TULip exported once per test run (shared by the workers: do not write)."""
    return built_once(tmp_path_factory, "tables", _export_shipped)


@pytest.fixture(scope="session")
def soccer_tables(exported_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The strategy's tables: the dynamic versions of its gaits where they exist, the others retimed
    (`gaitlab retime`), the kicks and the standing table."""
    from gaitlab.episodes import (
        DYNAMIC,
        DYNAMIC_ONLY_GAITS,
        KICKS,
        RETIMED_GAITS,
        gait_sources,
        gaits_to_retime,
    )

    def build(out: Path) -> None:
        static = gaits_to_retime(exported_tables)
        dynamic = [gait for gait in (*RETIMED_GAITS, *DYNAMIC_ONLY_GAITS) if gait not in static]
        dynamic = [gait for gait in dynamic if (exported_tables / f"{gait}{DYNAMIC}.table.npz").is_file()]
        if static:
            files = gait_sources(REPOSITORY / "gaits" / "tulip", static)
            done = run_gaitlab("retime", *map(str, files), "--out", str(out), timeout_s=600)
            assert done.returncode == 0, done.stderr[-3000:]
        for name in (*KICKS, "stand", *(gait + DYNAMIC for gait in dynamic)):
            shutil.copy(exported_tables / f"{name}.table.npz", out)

    return built_once(tmp_path_factory, "soccer_tables", build)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Under `pytest -n --dist loadgroup`, the tests of a module that use one of its module-scoped
    fixtures go to one worker (a group named after the module), so that the fixture is built once
    per run and not once per worker; tests already in a group keep it."""
    for item in items:
        if item.get_closest_marker("xdist_group") or not isinstance(item, pytest.Function):
            continue
        definitions = item._fixtureinfo.name2fixturedefs.values()
        if any(chain[-1].scope == "module" for chain in definitions):
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))
