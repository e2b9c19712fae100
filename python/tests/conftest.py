"""Shared fixtures of the Python tests: the repository root, the CLI binary built from the same
checkout, and a cheap design."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
PRESETS = [ROOT / "presets" / f"{n}.yaml" for n in ("dbb", "rpfs", "ssfs")]


def _binary() -> Path:
    exe = os.environ.get("TRACKCHECK_BIN")
    if exe:
        return Path(exe)
    # Where cargo puts it: CARGO_TARGET_DIR (relative to the root) if set, else target/.
    target = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
    path = target / "release" / "trackcheck"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--bin", "trackcheck"], cwd=ROOT, check=True
        )
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI in the repository root: `cli(*args)` → CompletedProcess (bytes)."""
    exe = _binary()

    def run(*args):
        env = dict(os.environ)
        env.pop("COLUMNS", None)
        env["NO_COLOR"] = "1"
        return subprocess.run(
            [str(exe), *map(str, args)], cwd=ROOT, capture_output=True, env=env
        )

    return run


@pytest.fixture(autouse=True)
def _in_root(monkeypatch):
    """Every test runs in the repository root, as the CLI calls do (relative file names in
    reports are then the same)."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def small():
    return DATA / "ssfs-small.yaml"
