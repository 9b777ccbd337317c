"""Debian packages some tests need (chromium, Mesa's software Vulkan driver), installed with apt-get
when missing: as root, as CI runs. Elsewhere the test is skipped with the reason."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest


def apt_install(package: str, timeout_s: float) -> None:
    """Install the Debian package `package` (apt-get update, then install), each step within
    `timeout_s` [s]; skip the calling test where apt-get or root is missing."""
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        pytest.skip(f"{package} is not installed and cannot be (apt-get needs root)")
    environment = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for command in (
        ["apt-get", "update"],
        ["apt-get", "install", "-y", "--no-install-recommends", package],
    ):
        done = subprocess.run(command, capture_output=True, text=True, env=environment, timeout=timeout_s)
        assert done.returncode == 0, (
            f"{' '.join(command)} failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
        )
