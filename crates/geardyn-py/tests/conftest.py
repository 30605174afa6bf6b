"""Shared fixtures: the ``geardyn`` CLI binary that the API is compared with.

The binary is ``$GEARDYN_CLI`` or ``target/release/geardyn`` at the repository
root (``cargo build --release -p geardyn-cli``; the project's test command
builds it before running pytest).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Callable, Dict, List

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli_path() -> Path:
    p = Path(os.environ.get("GEARDYN_CLI", ROOT / "target" / "release" / "geardyn"))
    if not p.is_file():
        pytest.fail(
            f"the geardyn CLI is not built at {p}: run `cargo build --release -p geardyn-cli` "
            "(or set GEARDYN_CLI); the API is tested against it"
        )
    return p


CliRunner = Callable[..., subprocess.CompletedProcess]  # type: ignore[type-arg]


@pytest.fixture(scope="session")
def cli(cli_path: Path) -> CliRunner:
    """Runs the CLI with arguments; fails the test on a non-zero exit unless ``check=False``."""

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:  # type: ignore[type-arg]
        r = subprocess.run([str(cli_path), *args], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"geardyn {' '.join(args)} exited {r.returncode}: {r.stderr}")
        return r

    return run


def read_json(path: Path) -> Any:
    return json.loads(path.read_text())


def read_csv(path: Path) -> Dict[str, List[str]]:
    """Columns of a CSV by name (cells as text; the CLI writes floats in the
    shortest form that reads back to the same f64)."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    assert len(set(header)) == len(header), f"duplicate column in {path}: {header}"
    cols: Dict[str, List[str]] = {h: [] for h in header}
    for line in lines[1:]:
        for h, v in zip(header, line.split(",")):
            cols[h].append(v)
    return cols
