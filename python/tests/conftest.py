"""Shared fixtures: the repository, the `eqln` command line to compare with, a quick search."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
QUICK_SEARCH = REPO / "tests" / "data" / "quick-search.json"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `eqln` binary of this checkout (built once if absent; `EQLN_BIN` overrides)."""
    given = os.environ.get("EQLN_BIN")
    if given:
        return pathlib.Path(given)
    binary = REPO / "target" / "release" / "eqln"
    if not binary.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "--bin", "eqln"], cwd=REPO, check=True
        )
    return binary


@pytest.fixture(scope="session")
def quick() -> dict:
    """The test suite's short search (one family, 60 epochs), as `--config` takes it."""
    return json.loads(QUICK_SEARCH.read_text())


def run(cli: pathlib.Path, *args: str, cwd: pathlib.Path) -> subprocess.CompletedProcess:
    out = subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out
