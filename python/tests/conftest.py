# Shared fixtures of the Python tests (ctest runs them with PYTHONPATH=build/python, HFGRID_BIN the
# built CLI and HFGRID_SOURCE_DIR the checkout; python/CMakeLists.txt).
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import hfgrid

SOURCE_DIR = pathlib.Path(os.environ.get("HFGRID_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BERLIN = SOURCE_DIR / "data" / "maps" / "Berlin_1_256.map"


@pytest.fixture
def cli():
    """Runs the built hfgrid CLI with an argument list and returns (exit code, parsed JSON or None, stderr)."""
    exe = os.environ.get("HFGRID_BIN")
    if not exe:
        pytest.skip("HFGRID_BIN is not set (ctest sets it)")

    def run(*args):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=120)
        out = json.loads(p.stdout) if p.stdout.strip() else None
        return p.returncode, out, p.stderr

    return run


def small_map():
    """A 12 x 9 map with a wall and an island: cells (H, W) = (9, 12)."""
    cells = np.zeros((9, 12), dtype=np.uint8)
    cells[2:7, 5] = hfgrid.DIRICHLET_OBSTACLE
    cells[1, 8:10] = hfgrid.DIRICHLET_OBSTACLE
    return hfgrid.Map(cells)
