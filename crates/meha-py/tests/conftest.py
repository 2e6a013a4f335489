"""Shared fixtures: the repository root and the `meha-explore` CLI the bindings are compared
against (``$MEHA_EXPLORE_BIN``, else ``target/release/meha-explore``, built if missing)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """Path of the meha-explore binary (built with cargo when not there yet)."""
    env = os.environ.get("MEHA_EXPLORE_BIN")
    if env:
        path = Path(env)
        assert path.is_file(), f"MEHA_EXPLORE_BIN={env} does not exist"
        return path
    path = ROOT / "target" / "release" / "meha-explore"
    if not path.is_file():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "meha-explore"], cwd=ROOT, check=True
        )
    return path


def run_cli(cli: Path, *args: str | os.PathLike[str], cwd: Path | None = None) -> str:
    """Run the CLI, fail the test with its stderr when it fails, return its stdout."""
    proc = subprocess.run(
        [str(cli), *map(str, args)], capture_output=True, text=True, cwd=cwd
    )
    assert proc.returncode == 0, f"meha-explore {args} failed:\n{proc.stderr}"
    return proc.stdout


def cli_json(cli: Path, *args: str | os.PathLike[str]) -> Any:
    return json.loads(run_cli(cli, *args))
