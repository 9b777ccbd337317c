"""The pre-commit hook of `.pre-commit-hooks.yaml`, run by the real `pre-commit` tool in a scratch git
repository of gaits: a commit of a broken phase file is refused with its file:line:column, the fixed
file is accepted. The hook comes from this checkout's HEAD (as a gait repository would pin a rev)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.gaitlab.sweeps import STEP_FORWARD
from tests.paths import REPOSITORY

HOOK = "gaitlab-check-installed"


def _run(command: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=300, check=False)


@pytest.fixture
def gait_repository(tmp_path: Path) -> tuple[Path, dict[str, str]]:
    """A git repository with the hook installed; its environment (gaitlab and pre-commit on PATH)."""
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=REPOSITORY, capture_output=True, text=True, check=True
    ).stdout.strip()
    shown = subprocess.run(
        ["git", "show", f"{head}:.pre-commit-hooks.yaml"], cwd=REPOSITORY, capture_output=True
    )
    if shown.returncode != 0:
        pytest.fail("HEAD has no .pre-commit-hooks.yaml: commit it before running this test")
    repository = tmp_path / "gaits-repo"
    (repository / "gaits").mkdir(parents=True)
    env = {
        **os.environ,
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
        "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-cache"),
        "GIT_AUTHOR_NAME": "gait designer",
        "GIT_AUTHOR_EMAIL": "designer@example.org",
        "GIT_COMMITTER_NAME": "gait designer",
        "GIT_COMMITTER_EMAIL": "designer@example.org",
    }
    (repository / ".pre-commit-config.yaml").write_text(
        f"repos:\n  - repo: {REPOSITORY}\n    rev: {head}\n    hooks:\n      - id: {HOOK}\n"
    )
    for command in (["git", "init", "-q"], [sys.executable, "-m", "pre_commit", "install"]):
        done = _run(command, repository, env)
        assert done.returncode == 0, done.stdout + done.stderr
    return repository, env


def test_a_broken_phase_file_is_refused_and_the_fixed_one_accepted(
    gait_repository: tuple[Path, dict[str, str]],
) -> None:
    repository, env = gait_repository
    good = STEP_FORWARD.read_text()
    broken = good.replace("lift_height_m: 0.04", "lift_hieght_m: 0.04")
    assert broken != good
    gait = repository / "gaits" / "step.yaml"
    gait.write_text(broken)
    _run(["git", "add", "-A"], repository, env)
    refused = _run(["git", "commit", "-m", "a step"], repository, env)
    output = refused.stdout + refused.stderr
    assert refused.returncode != 0, output
    assert "gaitlab check (installed gaitlab)" in output and "Failed" in output
    assert (
        "gaits/step.yaml:" in output
        and "unknown key 'lift_hieght_m' (did you mean 'lift_height_m'?)" in output
    )
    assert _run(["git", "log"], repository, env).returncode != 0  # nothing was committed
    gait.write_text(good)
    _run(["git", "add", "-A"], repository, env)
    accepted = _run(["git", "commit", "-m", "a step"], repository, env)
    assert accepted.returncode == 0, accepted.stdout + accepted.stderr
    output = accepted.stdout + accepted.stderr
    assert "gaitlab check (installed gaitlab)" in output and "Passed" in output
