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
        "--threads", 1, "--out", out, "--quiet")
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
    ("obstacle", "[2.5, 0.2, 3.0, 0.2, 3.0, 0.6, 2.6, 0.6]", "obstacle: the polygon does not close"),
    ("obstacle", "[2.5, 0.2, 3.0, 0.2, 3.0, 0.6]", "obstacle: expected a closed polygon"),
    ("obstacle", "[2.5, 0.2, 3.0, 0.6, 3.0, 0.2, 2.5, 0.6, 2.5, 0.2]", "obstacle:"),  # a bow tie
    ("open_wall", "[1.0, 0.5, 0.5]", "open_wall:"),
])
def test_bad_wall_geometry_exits_2_naming_the_key(sph, tmp_path, key, value, message):
    proc = sph("run", "--scene", "dam_break", "--set", f"{key}={value}", "--set", "resolution=10",
               "--set", "t_end=0.01", "--threads", 1, "--out", tmp_path / "bad", "--quiet", check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr


@pytest.mark.xfail(strict=True, reason="finding: at the contact line eq. 27 sums both phases, so a wall "
                   "particle just above the interface extrapolates the water's hydrostatic gradient and "
                   "underestimates the air's pressure; the air there moves (max speed 0.074 against 0.004 "
                   "with mirror walls, H/dx = 16, t = 1)")
def test_dummy_walls_spurious_speed_at_the_contact_line(sph, tmp_path):
    out = tmp_path / "h"
    sph("run", "--scene", "hydrostatic", "--set", "wall_model=dummy", "--set", "density_ratio=0.001",
        "--set", "resolution=16", "--set", "t_end=1", "--set", "output.frame_interval=0",
        "--threads", 1, "--out", out, "--quiet")
    # The bound of test_hydrostatic.py with mirror walls: 3 x the acoustic response 0.004 sqrt(gH)
    # to the interface's smoothing imbalance (mirror walls: 0.0042 at this time).
    assert summary(out)["metrics"]["max_speed"] <= 0.012


def test_bench_times_a_scene_as_run_takes_it(sph):
    # The single-phase dam break at H/dx = 10: a 20 x 10 column.
    proc = sph("bench", "--scene", "dam_break", "--set", "light_phase=none", "--set", "resolution=10",
               "--threads", 1, "--steps", 2, "--repeats", 1)
    rows = [line.split() for line in proc.stdout.splitlines()[2:]]
    assert len(rows) == 1 and rows[0][0] == "200" and "unstable" not in proc.stdout
    assert sph("bench", "--scene", "nope", check=False).returncode == 2


def _interpolated(name, T):
    """Z at T from a Martin & Moyce file (verification/references/data; '#' lines: provenance)."""
    import numpy as np

    from studies.viscosity import read_reference_csv, reference_dir
    rows = read_reference_csv(reference_dir() / name)
    t, z = (np.array([r[k] for r in rows]) for k in rows[0])
    return float(np.interp(T, t, z))


@pytest.fixture(scope="module")
def front_run(sph, tmp_path_factory):
    # Martin & Moyce's n^2 = 2 column: a = 0.5 H wide, H high; T = t sqrt(2g/a) = 2 t_star, Z = x/a.
    out = tmp_path_factory.mktemp("front") / "f"
    sph("run", "--scene", "dam_break", "--set", "light_phase=none", "--set", "column_width=0.5",
        "--set", "resolution=20", "--set", "t_end=2.1", "--set", "output.frame_interval=0",
        "--threads", 1, "--out", out, "--quiet")
    s = summary(out)
    assert s["status"] == "completed", s["reason"]  # the scene's mirror walls
    return s["metrics"]


def test_dam_break_with_dummy_walls_has_no_mirror_particles(sph, tmp_path):
    # The dummy particles are the tank's walls. Until 2026-12-24 the tank's box sides also
    # mirrored the fluid, so the water near them saw two walls: ~1.3 image particles per
    # fluid particle of the bottom and left rows (188 for 200 fluid at H/dx = 20).
    out = tmp_path / "d"
    sph("run", "--scene", "dam_break", "--set", "wall_model=dummy", "--set", "light_phase=none",
        "--set", "resolution=10", "--set", "t_end=0.05", "--set", "output.frame_interval=0",
        "--threads", 1, "--out", out, "--quiet")
    s = summary(out)
    assert s["status"] == "completed", s["reason"]
    assert s["wall_particles"] > 0
    assert s["peak_particles_with_ghosts"] == s["particles"] + s["wall_particles"]


@pytest.mark.xfail(strict=True, reason="finding: with dummy walls alone the front's tip sinks into the "
                   "floor (a particle 0.5 dx below it at t* = 1.58, H/dx = 20); the same with the wall's "
                   "own divergence velocity at H/dx = 40 (t* = 5.7), so the scene's default is mirror walls "
                   "(docs/verification/dam_break.md, \"Dummy walls alone\")")
def test_dry_dam_break_front_with_dummy_walls_alone_stays_above_the_floor(sph, tmp_path):
    out = tmp_path / "f"
    sph("run", "--scene", "dam_break", "--set", "wall_model=dummy", "--set", "light_phase=none",
        "--set", "column_width=0.5", "--set", "resolution=20", "--set", "t_end=2.1",
        "--set", "output.frame_interval=0", "--threads", 1, "--out", out, "--quiet")
    s = summary(out)
    # The monitor's bound: no particle more than 0.5 dx beyond a wall's surface.
    assert s["status"] == "completed", s["reason"]


def test_dam_break_front_below_the_shallow_water_bound(front_run):
    # Ritter's dam-break front (shallow water, no friction) moves at 2 sqrt(g h0), h0 = 2a the
    # column height: Z <= 1 + 2 sqrt(2 g a) t / a = 1 + 2 T. No real front outruns it.
    for t_star in (1, 2):
        assert front_run[f"front_t{t_star}"] / 0.5 <= 1 + 2 * (2 * t_star)


@pytest.mark.xfail(strict=True, reason="finding: the SPH front leads Martin & Moyce's fronts by 10-15% "
                   "(H/dx = 20-80, docs/verification/dam_break.md), as Koshizuka & Oka's MPS front does")
def test_dam_break_front_within_the_experiments(front_run):
    # Tolerance: the spread of the two Martin & Moyce experiments (a = 1.125, 2.25 in) at T.
    for t_star in (1, 2):
        T = 2 * t_star
        z = [_interpolated(f"dambreak_martin_moyce_1952_a{a}in.csv", T) for a in ("1.125", "2.25")]
        assert min(z) <= front_run[f"front_t{t_star}"] / 0.5 <= max(z)


def test_rayleigh_taylor_with_no_slip_dummy_walls_completes_a_short_run(sph, tmp_path):
    # To t = 3: with the reflected wall velocity in the divergence the same run ends at t = 2.26,
    # a heavy particle through the right wall (rayleigh_taylor.md); the scene's default is the
    # wall's own velocity.
    out = tmp_path / "rt"
    sph("run", "--scene", "rayleigh_taylor", "--set", "wall_model=dummy", "--set", "resolution=20",
        "--set", "t_end=3", "--set", "output.frame_interval=0", "--threads", 1, "--out", out, "--quiet")
    s = summary(out)
    assert s["status"] == "completed", s["reason"]
    assert s["wall_crossings"] == 0
    # Tips at t = 1 against the mirror-wall runs at 1/dx = 60 (rayleigh_taylor.md: 1.219, 0.779).
    # Their 40 -> 60 change is 0.006; at first order the error at 40 is 0.006 / (1 - 40/60) = 0.018,
    # so at 20 about 0.036.
    m = s["metrics"]
    assert abs(m["y_bubble_t1"] - 1.219) <= 0.036
    assert abs(m["y_spike_t1"] - 0.779) <= 0.036


@pytest.mark.parametrize("side_walls", ["no_slip", "free_slip"])
def test_dummy_walls_keep_a_symmetric_flow_symmetric(sph, tmp_path, side_walls):
    # Rayleigh-Taylor with wavelength 2: the interface y = 1 - a sin(pi x) is symmetric about
    # x = 1/2, and so is every later state. Mirror walls keep it to round-off (1e-13 dx at t = 1.5,
    # 1/dx = 20). The tank's corners once broke it: a wall particle on a corner's bisector took
    # the normal of the face that owns it (the bottom's at one corner, the side's at the other),
    # so its free-slip velocity differed from its mirror image's (2e-4 dx at t = 0.5 from the
    # corners). Round-off grows to ~1e-12 dx here; 1e-9 dx leaves three decades to it.
    from studies.frames import frame_index, read_frame

    out = tmp_path / "rt"
    sph("run", "--scene", "rayleigh_taylor", "--set", "wall_model=dummy", "--set", "wavelength=2",
        "--set", f"side_walls={side_walls}", "--set", "resolution=14", "--set", "t_end=0.4",
        "--set", "output.frame_interval=0.4", "--threads", 1, "--out", out, "--quiet")
    n, dx = 14, 1 / 14
    f = read_frame(frame_index(out)[-1][1])
    ids = f["id"].astype(int)
    x = dict(zip(ids, zip(f["x"], f["y"])))
    # Lattice ids: row j, column i is j n + i; its mirror image is column n - 1 - i.
    worst = max(abs(x[k][0] - (1 - x[k - k % n + n - 1 - k % n][0])) +
                abs(x[k][1] - x[k - k % n + n - 1 - k % n][1]) for k in ids)
    assert worst <= 1e-9 * dx


def test_dry_dam_break_runs_through_the_first_impact_without_creating_energy(sph, tmp_path):
    # The front reaches the right wall at t* ~ 2.5 and a jet rises up it. Its particles fly apart
    # and their continuity density falls to ~0.5 rho0 while the floor holds their pressure at 0:
    # no compression, so the monitor judges max(rho, rho_f) (theory.md). Before that rule the run
    # stopped at t* = 2.55 (H/dx = 20), and the unfloored elastic energy of those particles grew
    # the total from 0.97 to 2.45 by t* = 7. Nothing here adds energy: artificial viscosity
    # dissipates; the MLS resets (every 20 steps) move a density by ~1e-3 rho0, changing the
    # elastic energy by ~ sum m p/rho^2 d rho ~ 1e-3 of the total; 1% of the initial potential
    # energy leaves a factor 10 over that.
    import csv

    out = tmp_path / "dry"
    sph("run", "--scene", "dam_break", "--set", "light_phase=none", "--set", "resolution=16",
        "--set", "t_end=4", "--set", "output.frame_interval=0", "--threads", 1, "--out", out, "--quiet")
    s = summary(out)
    assert s["status"] == "completed", s["reason"]
    rows = list(csv.DictReader(open(out / "diagnostics.csv")))
    total = [float(r["total_energy"]) for r in rows]
    potential0 = float(rows[0]["potential_energy"])
    assert max(total) <= total[0] + 0.01 * potential0
