# Maps to and from NumPy (C order, x fastest: (H, W), (Z, Y, X)), OccupancyGrid data, and the
# metric frame of a ROS map written here (map_server's conventions, REP 103).
import math

import numpy as np
import pytest

import hfgrid
from conftest import BERLIN


def test_numpy_round_trip_2d_and_3d(tmp_path):
    cells = np.zeros((4, 6), dtype=np.int8)
    cells[1, 4] = hfgrid.DIRICHLET_OBSTACLE  # x = 4, y = 1
    m = hfgrid.Map(cells)
    assert m.shape == (4, 6) and m.extents == [6, 4] and m.dims == 2
    np.testing.assert_array_equal(m.cells, cells)
    assert not m.cells.flags.writeable
    vol = np.zeros((2, 3, 5), dtype=np.uint8)  # (Z, Y, X)
    vol[1, 2, 3] = hfgrid.NEUMANN_OBSTACLE
    v = hfgrid.Map(vol, periodic=[0])
    assert v.extents == [5, 3, 2] and v.periodic == [0]
    path = tmp_path / "vol.npy"
    hfgrid.save_map(str(path), v)
    np.testing.assert_array_equal(np.load(path), vol)  # the project's .npy layout
    back = hfgrid.load_map(str(path))
    np.testing.assert_array_equal(back.cells, vol)
    # a non-contiguous view is read too
    big = np.zeros((8, 12), dtype=np.uint8)
    big[::2, ::2][1, 4] = 1
    np.testing.assert_array_equal(hfgrid.Map(big[::2, ::2]).cells, big[::2, ::2])


def test_movingai_axes():
    m = hfgrid.load_map(str(BERLIN))
    text = BERLIN.read_text().splitlines()[4:]
    y, x = 5, 17
    assert (m.cells[y, x] != hfgrid.FREE) == (text[y][x] in "@OTW")


def test_occupancy_grid():
    width, height = 4, 3
    data = np.zeros(width * height, dtype=np.int8)
    data[0] = 100  # row 0 of an OccupancyGrid is the bottom row: cell (0, height - 1)
    data[width * 2 + 3] = -1  # the top row, x = 3: unknown
    m = hfgrid.Map.from_occupancy(data, width, height, resolution_m=0.05, origin=(1.0, 2.0, 0.0))
    assert m.cells[height - 1, 0] == hfgrid.DIRICHLET_OBSTACLE
    assert m.cells[0, 3] == hfgrid.DIRICHLET_OBSTACLE  # unknown cells are obstacles by default
    assert m.count(hfgrid.FREE) == 10
    assert m.metadata.metric and m.metadata.resolution_m == 0.05
    occ = m.to_occupancy()
    assert occ.dtype == np.int8 and occ[0] == 100 and occ[width * 2 + 3] == 100 and occ.sum() == 200


def write_ros_map(tmp_path, cells, resolution_m, origin):
    h, w = cells.shape
    pgm = tmp_path / "room.pgm"
    pix = np.where(cells == hfgrid.FREE, 254, 0).astype(np.uint8)  # map_saver's values
    pgm.write_bytes(b"P5\n%d %d\n255\n" % (w, h) + pix.tobytes())
    yaml = tmp_path / "room.yaml"
    yaml.write_text("image: room.pgm\nresolution: %r\norigin: [%r, %r, %r]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % (resolution_m, *origin))
    return yaml


def test_ros_metric_round_trip(tmp_path, cli):
    cells = np.zeros((20, 30), dtype=np.uint8)
    cells[5:15, 12] = hfgrid.DIRICHLET_OBSTACLE
    yaml = write_ros_map(tmp_path, cells, 0.1, (-1.0, 2.0, 0.0))
    m = hfgrid.load_map(str(yaml))
    md = m.metadata
    assert md.metric and md.format == "ros" and md.resolution_m == pytest.approx(0.1)
    np.testing.assert_array_equal(m.cells, cells)
    # cell (x, y) centre: X = ox + (x + 0.5) r, Y = oy + (H - y - 0.5) r
    X, Y = md.cell_to_world(3, 4, 20)
    assert X == pytest.approx(-1.0 + 3.5 * 0.1) and Y == pytest.approx(2.0 + 15.5 * 0.1)
    np.testing.assert_allclose(md.world_to_cell(X, Y, 20), [3, 4], atol=1e-12)
    assert md.cell_at_world(X, Y, 30, 20) == (3, 4)
    assert md.cell_at_world(-5.0, 0.0, 30, 20) is None
    assert hfgrid.world_point_cell((X, Y), m) == (3, 4)
    with pytest.raises(hfgrid.InputError):
        hfgrid.world_point_cell((-5.0, 0.0), m)
    # start and goal in metres, the path in metres, and the CLI's --start-world/--goal-world
    start_m, goal_m = (-0.75, 3.55), (1.75, 2.45)
    p = hfgrid.Planner(m, [hfgrid.world_point_cell(goal_m, m)])
    r = p.plan(hfgrid.world_point_cell(start_m, m))
    assert r.reached and r.path_world.shape == r.path.shape
    np.testing.assert_allclose(r.path_world, hfgrid.path_world(r.path, m), atol=1e-12)
    assert math.dist(r.path_world[-1], goal_m) < 0.1 * math.sqrt(2)
    code, j, err = cli("plan", "--map", yaml, "--start-world", "%r,%r" % start_m, "--goal-world", "%r,%r" % goal_m,
                       "--json")
    assert code == 0, err
    np.testing.assert_allclose(r.path_world, np.array(j["path_world"]), atol=1e-9)
    # saved with its frame, read back the same
    out = tmp_path / "copy.yaml"
    hfgrid.save_map(str(out), m)
    again = hfgrid.load_map(str(out))
    np.testing.assert_array_equal(again.cells, cells)
    assert again.metadata.origin == pytest.approx([-1.0, 2.0, 0.0])
