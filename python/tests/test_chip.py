# One run of the emulated chip, in a child process (SystemC allows one chip per process; the
# module refuses a second Chip in the same process, which the child checks too): the codes
# against the ideal field quantised to the ADC.
import os
import subprocess
import sys
import textwrap

import pytest

import hfgrid

pytestmark = pytest.mark.skipif(not hfgrid.has_chip, reason="configured without HFGRID_WITH_COSIM")

CHILD = textwrap.dedent("""
    import numpy as np
    import hfgrid
    cells = np.zeros((16, 16), dtype=np.uint8)
    cells[3:12, 7] = hfgrid.DIRICHLET_OBSTACLE
    m = hfgrid.Map(cells)
    chip = hfgrid.Chip(array=16, adc_bits=10)
    rd = chip.settle(m, [(13, 12)], bc="dirichlet")
    assert rd.codes.shape == (16, 16) and rd.codes.dtype == np.uint32, rd.codes.dtype
    phi, _ = hfgrid.solve(m, [(13, 12)])
    free = cells == hfgrid.FREE
    # code c says phi in [c, c + 1) / 2^B: settled to 1/2 LSB (the driver's bound), so the code's
    # centre lies within one LSB of 2^B phi
    err = np.abs(rd.codes[free] + 0.5 - phi[free] * 2 ** rd.adc_bits)
    assert err.max() <= 1.0, err.max()
    res = chip.plan(m, [(13, 12)], [(2, 2), (10, 3)])
    assert all(q.result.reached for q in res.queries), [q.result.reason for q in res.queries]
    try:
        hfgrid.Chip(array=16)
    except hfgrid.ComputationError as e:
        assert "one chip per process" in str(e), e
    else:
        raise AssertionError("a second Chip in one process was not refused")
    print("chip ok", err.max(), chip.cycles)
""")


def test_chip_codes_against_the_ideal_field():
    p = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "chip ok" in p.stdout
