"""The 200-variant sweep of walk_forward (examples/walk_forward_sweep.yaml: step length × lift height ×
CoM height) end to end on Ray (a local instance of 2 CPUs), its summary page rendered in headless
Chromium, and a plausible passing region: a higher CoM straightens the legs, so the fraction of
passing variants cannot grow with the CoM height, and longer steps at a high CoM are the first to go.
About 2 minutes on 2 cores; run with `make bench` (prints the figures and keeps the screenshot)."""

from __future__ import annotations

import itertools
import shutil
import time
from pathlib import Path

import matplotlib.image
import numpy as np
import pyarrow.parquet as pq

from gaitlab.cli import main
from tests.gaitlab.test_report import SCREENSHOTS, chromium, png_size, screenshot
from tests.paths import REPOSITORY

__all__ = ["chromium"]  # the fixture, used by name

SPEC = REPOSITORY / "examples" / "walk_forward_sweep.yaml"
KEPT = SCREENSHOTS / "sweep_walk_forward.png"


def test_a_200_variant_sweep_of_walk_forward(tmp_path: Path, chromium: Path) -> None:
    out = tmp_path / "sweep"
    started = time.perf_counter()
    arguments = [
        "sweep",
        str(SPEC),
        "--out",
        str(out),
        "--executor",
        "ray",
        "--address",
        "local",
        "--jobs",
        "2",
    ]
    code = main(arguments)
    wall = time.perf_counter() - started
    assert code == 0
    table = pq.read_table(out / "results.parquet").to_pydict()
    assert len(table["variant"]) == 200
    passed = np.array(table["passed"])
    com = np.array(table["walk.com_height_m"])
    step = np.array(table["walk.step_length_m"])
    heights = np.unique(com)
    fractions = [passed[com == h].mean() for h in heights]
    print(
        f"\n200 variants in {wall:.0f} s ({200 / wall:.2f} variants/s, 2 Ray workers): {passed.sum()} pass; "
        + "; ".join(f"CoM {h:.2f} m: {100 * f:.0f} % pass" for h, f in zip(heights, fractions, strict=True))
    )
    assert all(later <= earlier for earlier, later in itertools.pairwise(fractions))
    assert fractions[0] == 1.0 and fractions[-1] < 1.0
    for h in heights:
        at = com == h
        longest_passing = step[at & passed].max(initial=0.0)
        assert not np.any(at & ~passed & (step < longest_passing) & (np.array(table["status"]) == "error")), (
            f"at CoM {h:.2f} m a shorter step is unreachable while a longer one passes"
        )
    shot = tmp_path / "sweep.png"
    screenshot(chromium, out / "index.html", shot, tmp_path / "profile")
    assert png_size(shot) == (1280, 2400)
    pixels = matplotlib.image.imread(shot)[..., :3]
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    greens = float(np.mean((green > 0.35) & (red < 0.3) & (blue < 0.35)))
    reds = float(np.mean((red > 0.55) & (green < 0.25) & (blue < 0.25)))
    print(
        f"screenshot: {100 * greens:.2f} % green and {100 * reds:.2f} % red pixels (the figures' pass/fail)"
    )
    assert greens > 3e-4 and reds > 3e-4, "the figures did not render"
    KEPT.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(shot, KEPT)
    print(f"screenshot: {KEPT}")
