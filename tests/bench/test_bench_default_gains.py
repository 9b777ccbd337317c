"""Every shipped TULip behaviour played in MuJoCo on the default-gain rule's gains (docs/robots.md):
no fall, displacement and heading within 5 %, no joint at >= 95 % of its torque limit in more than 1 %
of the samples. `tests/integration/test_default_gains_playback.py` plays three of them in make test."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.integration.test_default_gains_playback import plays_on_default_gains
from tests.paths import REPOSITORY

BEHAVIOURS = sorted(p.stem for p in (REPOSITORY / "gaits" / "tulip").glob("*.yaml"))


@pytest.mark.parametrize("gait", BEHAVIOURS)
def test_every_tulip_behaviour_on_default_gains(exported_tables: Path, tmp_path: Path, gait: str) -> None:
    plays_on_default_gains(exported_tables, tmp_path, gait)
