"""Shared fixtures: the `epicyclic` CLI binary the Python results are compared with.

The binary is `$EPICYCLIC_CLI` when set, else the workspace's `target/release/epicyclic`; when
neither exists it is built once with `cargo build --release -p epicyclic-cli` (so the comparisons
never skip: a missing binary is built, a failed build is an error)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli() -> Path:
    given = os.environ.get("EPICYCLIC_CLI")
    path = Path(given) if given else ROOT / "target" / "release" / "epicyclic"
    if not path.exists():
        if given:
            raise FileNotFoundError(f"EPICYCLIC_CLI={given} does not exist")
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "epicyclic-cli", "--bin", "epicyclic"], cwd=ROOT, check=True
        )
    return path


@pytest.fixture(scope="session")
def run_cli(cli):
    """`run_cli(*args)` → CompletedProcess (text), never raising on a non-zero exit."""

    def run(*args: str, cwd=None) -> subprocess.CompletedProcess:
        return subprocess.run([str(cli), *args], capture_output=True, text=True, cwd=cwd)

    return run


@pytest.fixture(scope="session")
def cli_json(run_cli):
    """`cli_json(*args)` → the parsed JSON stdout of a successful CLI call."""

    def call(*args: str):
        done = run_cli(*args, "--format", "json")
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    return call
