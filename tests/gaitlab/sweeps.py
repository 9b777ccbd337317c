"""Small sweep specs for the tests: variants of the shipped step_forward (8.5 s, about 0.3 s each)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

from tests.paths import REPOSITORY

STEP_FORWARD = REPOSITORY / "gaits" / "tulip" / "primitives" / "step_forward.yaml"


def write_spec(folder: Path, variables: str, extra: str = "", name: str = "sweep.yaml") -> Path:
    """A spec over step_forward with the YAML `variables` block (indented two spaces) and `extra` keys."""
    folder.mkdir(parents=True, exist_ok=True)
    spec = folder / name
    spec.write_text(f"base: {STEP_FORWARD}\ntables: none\n{extra}variables:\n{variables}")
    return spec


GRID = (
    "  walk.step_length_m: {values: [0.06, 0.10, 0.30]}\n"
    "  walk.lift_height_m: {range: {start: 0.02, stop: 0.06, step: 0.02}}\n"
)
"""9 variants: 6 pass, the 0.30 m steps cannot be reached (recorded as errors)."""

LIFTS = "  walk.lift_height_m: {range: {start: 0.02, stop: 0.05, step: 0.005}}\n"
"""7 variants, all passing."""


def killed_mid_sweep(spec: Path, out: Path, options: list[str], finished: int = 2) -> dict[int, str]:
    """Run `gaitlab sweep spec --out out *options` as a driver process and SIGKILL it once `finished`
    variants are journaled: the journal's lines then, by variant index."""
    command = [sys.executable, "-m", "gaitlab", "sweep", str(spec), "--out", str(out), *options]
    driver = subprocess.Popen(command, cwd=REPOSITORY, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    journal = out / "journal.jsonl"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and driver.poll() is None:
        if journal.exists() and len(journal.read_text().splitlines()) >= finished:
            break
        time.sleep(0.05)
    driver.send_signal(signal.SIGKILL)
    _, err = driver.communicate()
    assert driver.returncode == -signal.SIGKILL, f"the driver ended by itself: {err.decode()[-2000:]}"
    return {json.loads(line)["index"]: line for line in journal.read_text().splitlines()}


def assert_resumed_without_redoing(out: Path, before: dict[int, str], variants: int) -> None:
    """After `--resume`: every variant journaled once, the lines journaled `before` kept as they were."""
    after = (out / "journal.jsonl").read_text().splitlines()
    assert sorted(json.loads(line)["index"] for line in after) == list(range(variants))  # every variant once
    assert after[: len(before)] == list(before.values())  # the finished ones kept, not redone
    assert (out / "results.csv").is_file()
