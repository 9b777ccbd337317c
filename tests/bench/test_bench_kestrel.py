"""The full sweep of issue 13's proof: every behaviour `gaitlab gaits init` writes for Kestrel (the
shipped gaits/kestrel/), exported and played in MuJoCo, does what it says within 5 % without a fall and
without a joint at >= 95 % of its torque limit in more than 1 % of the samples. Run with `make bench`;
`tests/integration/test_kestrel_pipeline.py` plays four of them in `make test`."""

from __future__ import annotations

from pathlib import Path

import pytest

from gaitlab.export import ExportResult, export_all, gait_files
from runtime.robot.model import load_robot
from tests.integration.test_kestrel_pipeline import does_what_it_says
from tests.paths import REPOSITORY

BEHAVIOURS = sorted(p.stem for p in (REPOSITORY / "gaits" / "kestrel").glob("*.yaml"))


@pytest.fixture(scope="module")
def tables(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("kestrel_tables")
    results = export_all(gait_files([REPOSITORY / "gaits" / "kestrel"]), out, ("npz",), jobs=2)
    assert all(isinstance(r, ExportResult) and r.report.passed for r in results)
    return out


@pytest.mark.parametrize("gait", BEHAVIOURS)
def test_every_kestrel_behaviour_does_what_it_says(tables: Path, gait: str) -> None:
    does_what_it_says(load_robot("kestrel"), tables / f"{gait}.table.npz")
