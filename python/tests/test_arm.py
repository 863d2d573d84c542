# Arms through the module against `hfgrid arm --json` (the same library call, solve_arm_problem).
import numpy as np
import pytest

import hfgrid
from conftest import SOURCE_DIR

WORKCELL = SOURCE_DIR / "docs" / "data" / "arm_workcell.yaml"
BOXES = SOURCE_DIR / "docs" / "data" / "arm_boxes.json"


def test_planar_arm_agrees_with_the_cli(cli):
    ws = hfgrid.load_map(str(WORKCELL))
    s = hfgrid.plan_planar_arm(ws, [0.5, 0.4], [2.5, -0.5], goal_xy_m=(0.605, 0.105), widths_m=[0.05, 0.04],
                               cspace_cells=[128])
    assert s.reached, s.reason
    assert s.cspace.shape == (128, 128) and s.cspace.dtype == np.uint8
    assert s.joint_path.shape[1] == 2 and s.effector_path_m.shape == (len(s.joint_path), 2)
    np.testing.assert_allclose(s.joint_path[0], [2.5, -0.5], atol=1e-9)
    code, j, err = cli("arm", "--workspace", WORKCELL, "--links", "0.5,0.4", "--widths", "0.05,0.04",
                       "--start-joints", "2.5,-0.5", "--goal-xy", "0.605,0.105", "--cspace-res", "128", "--json")
    assert code == 0, err
    assert j["reached"] and j["goal_cells"] == s.goal_cells
    np.testing.assert_allclose(s.joint_path, np.array(j["joint_path"]), atol=1e-12)
    np.testing.assert_allclose(s.effector_path_m, np.array(j["xy_path"]), atol=1e-12)


def test_spatial_arm_on_boxes():
    import json
    boxes = [(b["min"], b["max"]) for b in json.loads(BOXES.read_text())["boxes"]]
    s = hfgrid.plan_spatial_arm([0.3, 0.45, 0.4], [-1.2, 0.3, -0.6], boxes=boxes, goal_xyz_m=(0.25, 0.55, 0.15),
                                widths_m=[0.08, 0.05, 0.04], limits="-2.5:2.5,-0.5:2.5,-2.8:2.8", cspace_cells=[32])
    assert s.reached, s.reason
    assert s.cspace.shape == (32, 32, 32)
    assert s.effector_path_m.shape == (len(s.joint_path), 3)


def test_arm_errors():
    ws = hfgrid.load_map(str(WORKCELL))
    with pytest.raises(hfgrid.InputError, match="exactly one goal"):
        hfgrid.plan_planar_arm(ws, [0.5, 0.4], [0.0, 0.0])
    with pytest.raises(hfgrid.InputError, match="start_rad"):
        hfgrid.plan_planar_arm(ws, [0.5, 0.4], [0.0], goal_joints_rad=[1.0, 1.0])
