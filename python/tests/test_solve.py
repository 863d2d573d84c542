# solve against an independent sparse solve: the 5-point Laplace system built here with
# scipy.sparse (phi = 0 at the goal, 1 at obstacles and on the ghost ring outside the map,
# Connolly & Grupen 1993 eq. (3) and §3.2) and solved by spsolve.
import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import hfgrid
from conftest import BERLIN, small_map


def scipy_dirichlet(cells, goals):
    h, w = cells.shape
    fixed = np.full((h, w), np.nan)
    fixed[cells != hfgrid.FREE] = 1.0
    for x, y in goals:
        fixed[y, x] = 0.0
    free = np.argwhere(np.isnan(fixed))
    index = -np.ones((h, w), dtype=int)
    index[free[:, 0], free[:, 1]] = np.arange(len(free))
    rows, cols, vals = [], [], []
    b = np.zeros(len(free))
    for i, (y, x) in enumerate(free):
        rows.append(i), cols.append(i), vals.append(4.0)
        for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
            yy, xx = y + dy, x + dx
            if not (0 <= yy < h and 0 <= xx < w):
                b[i] += 1.0  # the ghost ring, held at 1
            elif index[yy, xx] >= 0:
                rows.append(i), cols.append(index[yy, xx]), vals.append(-1.0)
            else:
                b[i] += fixed[yy, xx]
    a = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(len(free), len(free)))
    phi = fixed.copy()
    phi[free[:, 0], free[:, 1]] = scipy.sparse.linalg.spsolve(a, b)
    return phi


def test_cholmod_agrees_with_scipy():
    m = small_map()
    goals = [(10, 7), (2, 1)]
    phi, rep = hfgrid.solve(m, goals, bc="dirichlet", method="cholmod")
    assert rep.converged and rep and rep.method == "cholmod"
    assert phi.shape == (9, 12) and phi.dtype == np.float64
    ref = scipy_dirichlet(m.cells, goals)
    np.testing.assert_allclose(phi, ref, rtol=0, atol=1e-8)


@pytest.mark.parametrize("method", ["jacobi", "gs", "sor", "rbsor", "mg"])
def test_every_method_converges_to_the_same_field(method):
    m = small_map()
    ref, _ = hfgrid.solve(m, [(10, 7)])
    phi, rep = hfgrid.solve(m, [(10, 7)], method=method, tol=1e-12)
    assert rep.converged, rep.reason
    assert rep.iterations > 0
    np.testing.assert_allclose(phi, ref, atol=1e-8)


def test_boundary_conditions():
    m = small_map()
    d, _ = hfgrid.solve(m, [(10, 7)], bc="dirichlet")
    n, _ = hfgrid.solve(m, [(10, 7)], bc="neumann")
    mixed, rep = hfgrid.solve(m, [(10, 7)], bc="mixed", k=0.25)
    assert rep.bc == "mixed"
    # eq. (9): phi = k phi_D + (1 - k) phi_N
    np.testing.assert_allclose(mixed, 0.25 * d + 0.75 * n, atol=1e-10)
    cells = m.cells.copy()
    cells[cells == hfgrid.DIRICHLET_OBSTACLE] = hfgrid.NEUMANN_OBSTACLE
    given, _ = hfgrid.solve(hfgrid.Map(cells), [(10, 7)], bc="given")
    np.testing.assert_allclose(given, n, atol=1e-10)


def test_report_matches_the_cli_keys(cli):
    code, j, err = cli("solve", "--map", str(BERLIN), "--goal", "128,127", "--json")
    assert code == 0, err
    _, rep = hfgrid.solve(hfgrid.load_map(str(BERLIN)), [(128, 127)])
    d = rep.to_dict()
    assert set(d) == set(j)
    assert d["free_cells"] == j["free_cells"] and d["cells"] == j["cells"]
