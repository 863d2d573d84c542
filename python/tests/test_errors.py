# Bad input raises hfgrid.InputError (a ValueError) naming what is wrong; the computation's own
# failures are hfgrid.ComputationError (a RuntimeError).
import numpy as np
import pytest

import hfgrid
from conftest import small_map


def test_classes():
    assert issubclass(hfgrid.InputError, ValueError)
    assert issubclass(hfgrid.ComputationError, RuntimeError)


def test_nonexistent_file():
    with pytest.raises(hfgrid.InputError, match="nonexistent"):
        hfgrid.load_map("/nonexistent/nowhere.map")
    with pytest.raises(ValueError):
        hfgrid.load_map("/nonexistent/nowhere.yaml")


def test_bad_coordinates():
    p = hfgrid.Planner(small_map(), [(10, 7)])
    with pytest.raises(hfgrid.InputError, match="outside"):
        p.plan((40, 2))
    with pytest.raises(hfgrid.InputError, match="coordinates"):
        p.plan((1, 2, 3))
    with pytest.raises(hfgrid.InputError, match="obstacle"):
        p.plan((5, 3))
    with pytest.raises(hfgrid.InputError):
        p.plan_many([(1, 1), (99, 99)])
    with pytest.raises(hfgrid.InputError, match="integers"):
        p.plan((1.5, 2))


def test_goal_outside():
    with pytest.raises(hfgrid.InputError) as e:
        hfgrid.solve(small_map(), [(12, 0)])
    assert isinstance(e.value, ValueError)
    with pytest.raises(hfgrid.InputError):
        hfgrid.Planner(small_map(), [(0, -1)])


def test_bad_options_and_arrays():
    with pytest.raises(hfgrid.InputError, match="method"):
        hfgrid.solve(small_map(), [(10, 7)], method="conjugate")
    with pytest.raises(hfgrid.InputError, match="bc"):
        hfgrid.solve(small_map(), [(10, 7)], bc="robin")
    with pytest.raises(hfgrid.InputError, match="dtype"):
        hfgrid.Map(np.zeros((3, 3)))
    with pytest.raises(hfgrid.InputError, match="code 7"):
        hfgrid.Map(np.full((3, 3), 7, dtype=np.uint8))
    with pytest.raises(hfgrid.InputError, match="code -1"):
        hfgrid.Map(np.full((3, 3), -1, dtype=np.int8))


def test_wrong_argument_types_stay_type_errors():
    with pytest.raises(TypeError):
        hfgrid.solve("not a map", [(1, 1)])
