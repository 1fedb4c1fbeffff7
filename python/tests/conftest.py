"""Shared fixtures: the `spinwing` command line these tests compare the Python module with.

The Rust test `tests/python.rs` (run by `cargo test --release`) sets SPINWING_BIN to the binary
cargo built; run by hand, pytest looks for it under $CARGO_TARGET_DIR or ./target.
"""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _binary() -> pathlib.Path:
    if "SPINWING_BIN" in os.environ:
        return pathlib.Path(os.environ["SPINWING_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "spinwing"


@pytest.fixture(scope="session")
def cli():
    """Runs `spinwing ARGS…`, returning the completed process (check=True unless told)."""
    binary = _binary()
    if not binary.exists():
        pytest.fail(f"the spinwing binary is not at {binary}: `cargo build --release` first")

    def run(*args, check=True):
        p = subprocess.run(
            [str(binary), *map(str, args)], capture_output=True, text=True, cwd=REPO
        )
        if check and p.returncode != 0:
            raise AssertionError(
                f"spinwing {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}"
            )
        return p

    return run
