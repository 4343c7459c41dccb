"""Shared fixtures: the repository, the `fathom` binary built beside the wheel."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def fathom_bin() -> Path:
    """The CLI of the same tree (FATHOM_BIN, else the release build in the target dir)."""
    if "FATHOM_BIN" in os.environ:
        return Path(os.environ["FATHOM_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "release" / "fathom"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    return path
