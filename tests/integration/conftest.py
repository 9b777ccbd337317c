from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def soccer_tables() -> Path:
    return Path("/work/wt/team/build/tables")
