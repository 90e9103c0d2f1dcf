"""Shared helpers: the repository's shipped cases and its release binary,
whose `--json` every module call is compared with."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
MESHES = ROOT / "meshes"
THREE_SPAN = MESHES / "three-span-section.toml"
# A bundle modelled as its subconductors is a line of wires: `Case` (one
# section) refuses it, naming the key (test_cli_agreement.py), and
# `gallop.Line` reads it (test_line.py), as it reads the lines of phases.
SUBCONDUCTORS = MESHES / "quad-bundle-300m-subconductors.toml"
SHIPPED = sorted(p for p in MESHES.glob("*.toml") if p != SUBCONDUCTORS)
LINES = sorted((MESHES / "lines").glob("*.toml"))


def gallop_binary() -> pathlib.Path:
    """The CLI to compare with: $GALLOP_BIN, else target/release/gallop
    (built by the README's test command before pytest runs)."""
    path = pathlib.Path(os.environ.get("GALLOP_BIN", ROOT / "target" / "release" / "gallop"))
    if not path.is_file():
        pytest.fail(f"{path}: no gallop binary to compare with (cargo build --release first)")
    return path


def cli(*args, check=True):
    """Runs the gallop CLI; returns the completed process."""
    p = subprocess.run(
        [str(gallop_binary()), *map(str, args)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    if check and p.returncode != 0:
        raise AssertionError(f"gallop {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def cli_json(*args):
    """`gallop ARGS --json`, parsed (Python's float parsing of serde's
    shortest round-trip digits gives back the exact f64)."""
    return json.loads(cli(*args, "--json").stdout)
