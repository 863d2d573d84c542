# The planner against the CLI (`hfgrid plan --json`, the same library call), many starts on one
# field, scenarios.
import numpy as np
import pytest

import hfgrid
from conftest import BERLIN, small_map


def test_plan_agrees_with_the_cli(cli):
    code, j, err = cli("plan", "--map", BERLIN, "--start", "111,243", "--goal", "128,127", "--bc", "mixed",
                       "--k", "0.5", "--json")
    assert code == 0, err
    m = hfgrid.load_map(str(BERLIN))
    r = hfgrid.Planner(m, [(128, 127)], bc="mixed", k=0.5).plan((111, 243))
    assert r.reached == j["reached"] and r.reachable == j["reachable"] and r.reason == j["reason"]
    assert r.escapes == j["escapes"]
    assert r.length == pytest.approx(j["length"], rel=1e-12)
    np.testing.assert_allclose(r.path, np.array(j["path"]), rtol=0, atol=1e-12)
    res = hfgrid.plan_paths(m, [(128, 127)], [(111, 243)], bc="mixed", k=0.5)
    assert not res.any_failed
    np.testing.assert_array_equal(res.results[0].path, r.path)


def test_plan_many_is_one_field_many_starts():
    m = hfgrid.load_map(str(BERLIN))
    p = hfgrid.Planner(m, [(128, 127)])
    starts = np.array([[111, 243], [10, 12], [200, 30], [128, 127]])
    many = p.plan_many(starts)
    assert len(many) == 4
    for s, r in zip(starts, many):
        one = p.plan(tuple(s))
        assert r.reached == one.reached and r.length == one.length
        np.testing.assert_array_equal(r.path, one.path)
        assert r.path.shape[1] == 2
        np.testing.assert_array_equal(r.path[0], s)
    assert many[3].reason == "the start is a goal"


def test_fields_are_numpy_in_the_maps_shape():
    m = small_map()
    p = hfgrid.Planner(m, [(10, 7)])
    phi, lg = p.field_phi(), p.field_log()
    assert phi.shape == lg.shape == (9, 12)
    ref, _ = hfgrid.solve(m, [(10, 7)])
    np.testing.assert_allclose(phi, ref, atol=1e-10)
    free = m.cells == hfgrid.FREE
    np.testing.assert_allclose(np.exp(lg[free]), 1.0 - ref[free], rtol=1e-8, atol=1e-14)
    assert np.all(np.isneginf(lg[m.cells == hfgrid.DIRICHLET_OBSTACLE]))
    assert p.map.cells[7, 10] == hfgrid.GOAL


def test_unreachable_start_is_a_value():
    cells = np.zeros((5, 9), dtype=np.int8)
    cells[:, 4] = hfgrid.DIRICHLET_OBSTACLE
    r = hfgrid.Planner(hfgrid.Map(cells), [(7, 2)]).plan((1, 2))
    assert not r.reachable and not r.reached and r.reason.startswith("no path")


def test_goal_in_an_obstacle_warns():
    m = small_map()
    with pytest.warns(UserWarning):
        p = hfgrid.Planner(m, [(5, 3), (10, 7)])
    assert len(p.warnings) == 1


def test_scenarios(tmp_path):
    scen = tmp_path / "Berlin_1_256.map.scen"
    scen.write_text("".join(BERLIN.with_name("Berlin_1_256.map.scen").read_text().splitlines(True)[:3]))
    m = hfgrid.load_map(str(BERLIN))
    runs = hfgrid.run_scenarios(m, str(scen), bc="mixed", ks=[0.0, 1.0], keep_paths=True)
    assert len(runs) == 2 and [r.k for r in runs] == [0.0, 1.0]
    for run in runs:
        assert run.reached == 2 and run.failures == 0
        assert hfgrid.check_crossings(m, run) == 0
        assert run.results[0].scenario.line == 2
        assert run.results[0].path.shape[1] == 2
    csv = hfgrid.scenario_csv("Berlin_1_256.map", runs, True).splitlines()
    assert csv[0].startswith("map,line") and len(csv) == 5
    # one worker: the same scenarios, every path still reaches its goal
    one = hfgrid.run_scenarios(m, str(scen), bc="mixed", ks=[0.0, 1.0], jobs=1)
    assert [(r.reached, r.failures) for r in one] == [(2, 0), (2, 0)]
    with pytest.raises(ValueError, match="jobs"):
        hfgrid.run_scenarios(m, str(scen), bc="mixed", jobs=-1)
    # the map factored once for both goals, against the fields solved one by one
    fac = hfgrid.run_scenarios(m, str(scen), bc="mixed", ks=[0.0, 1.0], fields="map-factor")
    per = hfgrid.run_scenarios(m, str(scen), bc="mixed", ks=[0.0, 1.0], fields="per-scenario")
    assert [r.factor_fields for r in fac] == [4, 4] and fac[0].factor_s > 0 and fac[0].factor_note == ""
    assert [r.factor_fields for r in per] == [0, 0] and per[0].factor_s == 0
    for f, p in zip(fac, per):
        assert (f.reached, f.failures) == (p.reached, p.failures) == (2, 0)
        for a, b in zip(f.results, p.results):
            assert abs(a.length - b.length) <= 0.05 * b.length
    with pytest.raises(ValueError, match="fields: 'cholesky' is not one of"):
        hfgrid.run_scenarios(m, str(scen), fields="cholesky")
