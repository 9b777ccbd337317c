"""Debian packages some tests need (chromium, Mesa's software Vulkan driver), installed with apt-get
when missing: as root, as CI runs. Elsewhere the test is skipped with the reason."""

from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

LOCK_FILE = Path(tempfile.gettempdir()) / "gaitlab-tests-apt.lock"
"""Held while apt-get runs, so that two test workers installing different packages take turns instead
of one failing on dpkg's lock."""


def apt_install(package: str, timeout_s: float) -> None:
    """Install the Debian package `package` (apt-get update, then install), each step within
    `timeout_s` [s], one test process at a time (apt itself also waits for a lock another program
    holds); skip the calling test where apt-get or root is missing."""
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        pytest.skip(f"{package} is not installed and cannot be (apt-get needs root)")
    environment = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    wait = ["-o", f"DPkg::Lock::Timeout={int(timeout_s)}"]
    with LOCK_FILE.open("a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        for command in (
            ["apt-get", *wait, "update"],
            ["apt-get", *wait, "install", "-y", "--no-install-recommends", package],
        ):
            done = subprocess.run(command, capture_output=True, text=True, env=environment, timeout=timeout_s)
            assert done.returncode == 0, (
                f"{' '.join(command)} failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
            )
