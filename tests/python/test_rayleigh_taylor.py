"""The Rayleigh-Taylor benchmark at a coarse resolution (1/dx = 30, t = 1.5, ~10 s a run).

The interface y = 1 - 0.15 sin(2 pi x) is lowest at x = 1/4 and highest at x = 3/4,
so the heavy fluid must fall near x = 1/4 (the spike) and the light fluid rise near
x = 3/4 (the bubble). A scene with the phases, gravity or the initial pressure the
wrong way round, or walls that hold the fluid, fails these. Positions and energies
measured: docs/verification/rayleigh_taylor.md.
"""

import subprocess

import numpy as np
import pytest

from studies.contour_tips import goncharov_velocities, tip_velocities
from studies.runner import Case, run_cases, sph_executable

RESOLUTION = 30
DX = 1.0 / RESOLUTION
FORMULATIONS = ("colagrossi_landrini", "monaghan")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    # And Colagrossi-Landrini with the full viscous stress (mu jumps 1.8-fold at the interface).
    sets = [{"formulation": f} for f in FORMULATIONS] + [{"viscous_stress": "full"}]
    cases = [Case("rayleigh_taylor", {**s, "resolution": RESOLUTION, "t_end": 1.5, "output.frame_interval": 0})
             for s in sets]
    results = run_cases(cases, tmp_path_factory.mktemp("rt"), jobs=2, progress=False)
    return dict(zip(FORMULATIONS + ("full_viscous_stress",), results))


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_fingers_move_the_right_way_on_the_right_side(runs, formulation):
    r = runs[formulation]
    assert r.summary["status"] == "completed", r.summary["reason"]
    m = r.metrics
    # Measured at t = 1.5: bubble +0.14 (CL) / +0.08 (Monaghan), spike -0.16 / -0.08 from
    # the lattice's initial tips; more than one spacing either way.
    assert m["y_bubble"] > m["y_bubble_t0"] + DX
    assert m["y_spike"] < m["y_spike_t0"] - DX
    assert m["y_bubble_t1"] > m["y_bubble_t0"]  # already rising at t = 1
    assert m["y_spike_t1"] < m["y_spike_t0"]
    assert 0.5 < m["x_bubble"] < 1.0
    assert 0.0 < m["x_spike"] < 0.5
    d = r.diagnostics()
    # The tips move monotonically once the flow is under way (not at the acoustic start).
    late = d["t_star"] > 0.5
    assert (np.diff(d["y_bubble"][late]) > -0.5 * DX).all()
    assert (np.diff(d["y_spike"][late]) < 0.5 * DX).all()


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_potential_energy_released_and_no_energy_created(runs, formulation):
    m = runs[formulation].metrics
    assert m["potential_energy"] < 0.0
    assert m["kinetic_energy"] > 0.0
    # Viscosity only dissipates: the kinetic energy gained is less than the potential
    # energy released (measured at t = 1.5: 80% Colagrossi-Landrini, 62% Monaghan).
    # (energy_change also counts the elastic energy since the energy budget: see below.)
    assert m["kinetic_energy"] + m["potential_energy"] < 0.0
    assert m["kinetic_energy"] > 0.5 * -m["potential_energy"]


def test_the_full_energy_budget_does_not_grow(runs):
    # Viscosity and the artificial terms only take energy out of kinetic + potential + elastic,
    # whichever form the viscous stress takes.
    # (With the no-slip images' velocity -u in the continuity equation too, this grew by 7% of
    # the released potential energy: test_energy_budget.py.)
    for r in runs.values():
        assert r.metrics["energy_change"] < 0.0


def test_the_benchmark_set_up_with_no_slip_mirror_walls_completes(tmp_path):
    # The benchmark's own walls (no-slip everywhere, the scene's default) to its t = 5 at a
    # coarse 1/dx = 20 (~5 s). With the no-slip image velocity -u in the continuity equation
    # too, this run ended on the density bound at t = 2.78 (particles at the side walls), as
    # the 1/dx = 40 and 60 runs did at 3.30-4.33 (rayleigh_taylor.md); the bound is the
    # monitor's stated 20% (theory.md, stability monitor).
    r = run_cases([Case("rayleigh_taylor", {"resolution": 20, "t_end": 5.0, "output.frame_interval": 0})],
                  tmp_path, jobs=1, progress=False)[0]
    assert r.summary["status"] == "completed", r.summary["reason"]
    assert r.metrics["energy_change"] < 0.0  # viscosity only takes energy out


def test_periodic_sides_need_a_whole_number_of_wavelengths():
    p = subprocess.run([sph_executable(), "run", "--scene", "rayleigh_taylor", "--set", "side_walls=periodic",
                        "--set", "wavelength=0.3", "--dry-run"], capture_output=True, text=True)
    assert p.returncode == 2
    assert "wavelength" in p.stderr and len(p.stderr.strip().splitlines()) == 1


# --- Tip velocities against Goncharov's (2002) potential-flow terminal velocities ------------------
#
# Inviscid, periodic, no artificial terms (the model's flow), 1/dx = 40, to t = 3 (~20 s of CPU a run); tips from the
# C = 1/2 contour of the colour field on the bubble's and the spike's centre lines
# (studies/contour_tips.py), frames every 0.05; velocity = least-squares slope over t in [2, 3].
# The window starts after the overshoot of the large initial amplitude (k a0 = 0.94), which
# docs/verification/rayleigh_taylor.md shows in [1.5, 2].
#
# Tolerance, relative to Goncharov's U (derived, not fitted to a run):
# - measurement: the C = 1/2 crossing lies in the gap between the last particle row of one phase
#   and the first of the other (<= dx wide), so as particles stream past the tip it moves about
#   the interface by at most eps = dx/2. A least-squares slope through points with errors bounded
#   by eps over a window of length T is off by at most eps sum|t - t_mean| / sum (t - t_mean)^2
#   = 3 eps / T (the worst case, an error step of 2 eps in the middle of the window).
#   dx = 1/40, T = 1: 0.0375 = 24.4% of U_b = 0.154, 18.2% of U_s = 0.206.
# - model: a Layzer-type one-harmonic expansion about the tip. Goncharov compares it with
#   simulations in figures, with no error bar; at A = 1 (2D) its sqrt(g / 3k) = 0.230 sqrt(g lambda)
#   is the exact steady bubble's 0.23 (Garabedian 1957) to the digits quoted. We allow 10% at
#   A = 0.29: our allowance, not the paper's.
# - walls: the model's fluids are unbounded. A wall at distance d from a tip changes the tip's
#   potential-flow (added-mass) term by O(e^{-2 k d}); the test requires d >= 0.25 at t = 3
#   (asserted below), so e^{-2 k d} <= e^{-pi} = 4.3%.
# - compressibility: Mach (U / c)^2 < (0.21 / 14)^2 = 2e-4, nothing.
# Total: bubble 24.4 + 10 + 4.3 = 38.7%, spike 18.2 + 10 + 4.3 = 32.5%.
# Loose at a CI resolution by construction (the measurement term is 1.5 dx / T); the finer runs of
# docs/verification/rayleigh_taylor.md are closer.

GONCHAROV_RESOLUTION = 40
GONCHAROV_WINDOW = (2.0, 3.0)
MODEL_ALLOWANCE = 0.10
WALL_DISTANCE = 0.25


def goncharov_tolerance(u: float) -> float:
    eps = 0.5 / GONCHAROV_RESOLUTION
    window = GONCHAROV_WINDOW[1] - GONCHAROV_WINDOW[0]
    wall = np.exp(-2.0 * 2.0 * np.pi * WALL_DISTANCE)
    return 3.0 * eps / window / u + MODEL_ALLOWANCE + wall


@pytest.fixture(scope="module")
def inviscid_runs(tmp_path_factory):
    sets = {"resolution": GONCHAROV_RESOLUTION, "t_end": GONCHAROV_WINDOW[1], "side_walls": "periodic",
            "reynolds": float("inf"), "artificial_viscosity_alpha": 0.0, "xsph_epsilon": 0.0,
            "density_reinit_interval": 0, "output.frame_interval": 0.05}
    cases = [Case("rayleigh_taylor", {"formulation": f, **sets}) for f in FORMULATIONS]
    results = run_cases(cases, tmp_path_factory.mktemp("rt_goncharov"), jobs=2, progress=False)
    return dict(zip(FORMULATIONS, results))


def test_goncharov_terminal_velocities_are_the_documented_ones():
    # A = 0.8 / 2.8, k = 2 pi, g = 1 (docs/verification/rayleigh_taylor.md).
    u_b, u_s = goncharov_velocities(0.8 / 2.8, 2.0 * np.pi)
    assert u_b == pytest.approx(0.1536, abs=1e-4)
    assert u_s == pytest.approx(0.2060, abs=1e-4)
    assert goncharov_tolerance(u_b) == pytest.approx(0.387, abs=0.001)
    assert goncharov_tolerance(u_s) == pytest.approx(0.325, abs=0.001)


@pytest.mark.parametrize("formulation", [
    pytest.param("colagrossi_landrini", marks=pytest.mark.xfail(
        strict=False, reason="finding: inviscid Colagrossi-Landrini mixes at the particle scale (heavy "
        "particles all through the bubble, light ones in the spike) and the bubble loses its mirror "
        "symmetry about x = 3/4 by t = 2.5, so its centre-line tips are not the model's: U_b -38%, "
        "U_s +21% at 1/dx = 40 (-42%, -31% at 30); not strict, the mixing is chaotic and its numbers "
        "move with the resolution and with any change of the walls (docs/verification/rayleigh_taylor.md)")),
    "monaghan"])
def test_tip_velocities_agree_with_goncharov(inviscid_runs, formulation):
    r = inviscid_runs[formulation]
    assert r.summary["status"] == "completed", r.summary["reason"]
    v = tip_velocities(r.directory, *GONCHAROV_WINDOW)
    t, b, s = v["t"], v["y_bubble"], v["y_spike"]
    late = t >= GONCHAROV_WINDOW[0] - 1e-9
    assert np.isfinite(b[late]).all() and np.isfinite(s[late]).all()
    # The comparison's premise: tips at least WALL_DISTANCE from the walls (top 2, bottom 0).
    assert b[late].max() < 2.0 - WALL_DISTANCE and s[late].min() > WALL_DISTANCE
    for name in ("bubble", "spike"):
        u, theory = v[f"U_{name}"], v[f"goncharov_{name}"]
        tol = goncharov_tolerance(theory)
        assert abs(u / theory - 1.0) < tol, f"{name}: {u:.4f} vs Goncharov {theory:.4f} (tolerance {tol:.0%})"
