"""Shared helpers: the `endonav` command line, built from this repository if needed."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_path() -> str:
    env = os.environ.get("ENDONAV_BIN")
    if env:
        return env
    # Build the binary of this checkout (debug profile; CARGO_TARGET_DIR is respected).
    subprocess.run(
        ["cargo", "build", "--quiet", "--features", "onnx", "--bin", "endonav", "--manifest-path", str(REPO / "Cargo.toml")],
        check=True,
    )
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps", "--manifest-path", str(REPO / "Cargo.toml")],
        check=True,
        capture_output=True,
        text=True,
    )
    return str(Path(json.loads(meta.stdout)["target_directory"]) / "debug" / "endonav")


@pytest.fixture(scope="session")
def endonav_cli():
    """A function running `endonav ARGS...` and failing the test on a non-zero exit."""
    path = _cli_path()
    assert shutil.which(path) or Path(path).is_file(), f"no endonav binary at {path}"

    def run(*args, cwd=None, ok=True):
        p = subprocess.run([path, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert not ok or p.returncode == 0, f"endonav {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
        return p

    return run


def read_dataset(path):
    """`dataset.csv` as a float64 array (header dropped) and its column names."""
    import numpy as np

    with open(path) as f:
        names = f.readline().strip().split(",")
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2), names
