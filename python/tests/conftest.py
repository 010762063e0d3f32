"""Shared fixtures: a small box (60 grains, an intruder, forces written), its
trajectory written once by the CLI, and helpers to run the CLI."""
import os
import subprocess
import sys

import pytest

import shakebox

BINARY = os.environ.get("SHAKEBOX_BINARY", "shakebox")

# A box small enough that a run takes a fraction of a second.
SMALL = {
    "box": {"width_cm": 16.0, "frequency_hz": 3.0},
    "grains": {"count": 60},
    "intruder": {"radius_cm": 2.0},
    "run": {"settle_s": 0.5, "duration_s": 2.0, "seed": 7},
    "output": {"frames_per_period": 4, "forces": True},
}

SMALL_TOML = """
[box]
width_cm = 16.0
frequency_hz = 3.0
[grains]
count = 60
[intruder]
radius_cm = 2.0
[run]
settle_s = 0.5
duration_s = 2.0
seed = 7
[output]
frames_per_period = 4
forces = true
"""


def cli(*args, check=True):
    """Runs the shakebox executable; returns the CompletedProcess (text)."""
    result = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"shakebox {' '.join(map(str, args))} exited {result.returncode}:\n"
                             f"{result.stdout}{result.stderr}")
    return result


@pytest.fixture(scope="session")
def work_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("shakebox")


@pytest.fixture(scope="session")
def small_toml(work_dir):
    path = work_dir / "small.toml"
    path.write_text(SMALL_TOML)
    return path


@pytest.fixture(scope="session")
def cli_trajectory(work_dir, small_toml):
    """The small box's trajectory as `shakebox run` writes it."""
    path = work_dir / "small_cli.h5"
    cli("run", small_toml, "-o", path, "-q")
    return path
