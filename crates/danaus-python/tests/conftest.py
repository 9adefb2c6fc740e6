"""Shared fixtures: the workspace root, the `danaus` command-line binary, the recorded
trial (``<workspace>/../shared``, or ``DANAUS_SHARED_DIR``), temporary directories."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

WORKSPACE = pathlib.Path(__file__).resolve().parents[3]
SYNTHETIC_TRIAL = WORKSPACE / "data" / "trials" / "monarch_synthetic.csv"


def shared_dir() -> pathlib.Path:
    env = os.environ.get("DANAUS_SHARED_DIR")
    return pathlib.Path(env) if env else WORKSPACE.parent / "shared"


def recorded_trial() -> pathlib.Path:
    """The recorded Monarch flight; skips the test (visibly) when it is absent, fails it
    when ``DANAUS_REQUIRE_SHARED=1``."""
    path = shared_dir() / "data" / "vicon" / "monarch_trial_196.csv"
    if not path.exists():
        if os.environ.get("DANAUS_REQUIRE_SHARED") == "1":
            pytest.fail(f"DANAUS_REQUIRE_SHARED=1 but the recorded trial {path} is absent")
        pytest.skip(f"the recorded trial {path} is absent (set DANAUS_SHARED_DIR)")
    return path


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `danaus` binary cargo built in this workspace (``DANAUS_BIN`` overrides; built
    with ``cargo build -p danaus`` when missing)."""
    env = os.environ.get("DANAUS_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("debug", "release"):
        path = WORKSPACE / "target" / profile / "danaus"
        if path.exists():
            return path
    subprocess.run(
        ["cargo", "build", "-p", "danaus", "--bin", "danaus"], cwd=WORKSPACE, check=True
    )
    return WORKSPACE / "target" / "debug" / "danaus"


def run_cli(cli: pathlib.Path, *args: str, quiet: bool = True) -> subprocess.CompletedProcess:
    flags = ["--quiet"] if quiet else []
    return subprocess.run(
        [str(cli), *flags, *args], cwd=WORKSPACE, capture_output=True, text=True
    )
