# A sweep config into a CSV; its co-simulated run runs in a child process, which must be the hfgrid
# executable (found beside the module), not the Python interpreter.
import csv
import json
import os
import pathlib

import pytest

import hfgrid

pytestmark = pytest.mark.skipif(not hfgrid.has_sweep, reason="configured without HFGRID_WITH_SUNDIALS")


def test_the_child_is_the_hfgrid_executable(monkeypatch):
    monkeypatch.delenv("HFGRID_SWEEP_CHILD", raising=False)
    exe = hfgrid.sweep_executable()
    assert exe is not None
    assert pathlib.Path(exe).name == "hfgrid"
    if os.environ.get("HFGRID_BIN"):
        assert pathlib.Path(exe).resolve() == pathlib.Path(os.environ["HFGRID_BIN"]).resolve()
    monkeypatch.setenv("HFGRID_SWEEP_CHILD", "/some/where/hfgrid")
    assert hfgrid.sweep_executable() == "/some/where/hfgrid"


def test_run_sweep(tmp_path, monkeypatch):
    monkeypatch.delenv("HFGRID_SWEEP_CHILD", raising=False)
    adc = ["ideal", "cosim"] if hfgrid.has_chip else ["ideal"]
    cfg = tmp_path / "tiny.json"
    cfg.write_text(json.dumps({"sweep": {"n": [16], "boundary": ["dirichlet"], "adc_bits": [8], "adc": adc},
                               "settings": {"t_max_s": 0.05}}))
    out = tmp_path / "tiny.csv"
    s = hfgrid.run_sweep(str(cfg), str(out), jobs=1)
    assert s["total"] == len(adc) and s["ran"] == len(adc) and s["errors"] == 0, s
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == len(adc)
    assert all(not r["status"].startswith("error") for r in rows), [r["status"] for r in rows]
    again = hfgrid.run_sweep(str(cfg), str(out))
    assert again["skipped"] == len(adc) and again["ran"] == 0
