# The emulator's settled array against its DC operating point and against CHOLMOD (with ideal
# clamps the DC point of the linear model is the Dirichlet field scaled by V_high).
import numpy as np
import pytest

import hfgrid
from conftest import small_map

pytestmark = pytest.mark.skipif(not hfgrid.has_emulator, reason="configured without HFGRID_WITH_SUNDIALS")


def test_settle_reaches_the_dc_point_and_the_field():
    m = small_map()
    e = hfgrid.Emulator(m, goals=[(10, 7)], ideal_clamps=True)
    v0 = e.voltages()
    assert v0.shape == (9, 12) and e.time_s == 0.0
    r = e.run_until_settled(tol_volt=1e-4, t_max_s=1e-3)
    assert r.settled and r.settling_time_s > 0.0 and r.max_error_volt <= 1e-4
    v, dc = e.voltages(), e.dc_voltages()
    assert np.max(np.abs(v - dc)) <= 1e-4
    phi, _ = hfgrid.solve(m, [(10, 7)])
    np.testing.assert_allclose(dc / e.v_high_volt, phi, atol=1e-6)


def test_transient_and_overrides():
    m = small_map()
    e = hfgrid.Emulator(m, goals=[(10, 7)], process_overrides={"c_node_farad": 100e-15})
    e.advance_to(1e-9)
    assert e.time_s == pytest.approx(1e-9)
    early = e.max_error_to_dc()
    e.advance_to(1e-6)
    assert e.max_error_to_dc() < early
    with pytest.raises(hfgrid.InputError):
        e.advance_to(0.0)
    with pytest.raises(hfgrid.InputError, match="not a process parameter"):
        hfgrid.Emulator(m, process_overrides={"c_node": 1.0})
