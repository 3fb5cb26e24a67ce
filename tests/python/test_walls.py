"""Dummy-particle walls (Adami, Hu & Adams 2012) and the wall geometry (docs/verification/dam_break.md)."""

import json

import pytest


def summary(out):
    return json.loads((out / "summary.json").read_text())


def test_dummy_walls_hold_a_two_phase_column_at_rest(sph, tmp_path):
    # The interface of the column (ratio 0.001) meets both side walls: each wall particle
    # holds a water and an air state there.
    out = tmp_path / "h"
    sph("run", "--scene", "hydrostatic", "--set", "wall_model=dummy", "--set", "density_ratio=0.001",
        "--set", "resolution=16", "--set", "t_end=1", "--set", "output.frame_interval=0",
        "--out", out, "--quiet")
    s = summary(out)
    assert s["status"] == "completed", s["reason"]
    assert s["wall_particles"] > 0
    # No fluid particle is ever found beyond a wall surface.
    assert s["wall_crossings"] == 0
    m = s["metrics"]
    # The same bound as with mirror walls (test_hydrostatic.py): the interface kink smoothed
    # over one h, (1 - ratio) h/H with h = 1.5 dx, H = 16 dx. The wall pressure is the
    # extrapolated hydrostatic one, so the wall adds no error of this order.
    assert m["pressure_error_l2"] <= (1 - 0.001) * 1.5 / 16
    # The interface stays within a tenth of a particle spacing.
    assert abs(m["interface_drift"]) <= 0.1 / 16


@pytest.mark.parametrize("key,value,message", [
    ("obstacle", "[2.5, 0.2, 3.0, 0.2, 3.0, 0.6]", "obstacle: the polygon does not close"),
    ("open_wall", "[1.0, 0.5, 0.5, 0.5]", "open_wall:"),
])
def test_bad_wall_geometry_exits_2_naming_the_key(sph, tmp_path, key, value, message):
    proc = sph("run", "--scene", "dam_break", "--set", f"{key}={value}", "--set", "resolution=10",
               "--set", "t_end=0.01", "--out", tmp_path / "bad", "--quiet", check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr
