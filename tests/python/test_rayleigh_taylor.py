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

from studies.runner import Case, run_cases, sph_executable

RESOLUTION = 30
DX = 1.0 / RESOLUTION
FORMULATIONS = ("colagrossi_landrini", "monaghan")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    cases = [Case("rayleigh_taylor", {"formulation": f, "resolution": RESOLUTION, "t_end": 1.5,
                                      "output.frame_interval": 0}) for f in FORMULATIONS]
    results = run_cases(cases, tmp_path_factory.mktemp("rt"), jobs=2, progress=False)
    return dict(zip(FORMULATIONS, results))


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


@pytest.mark.xfail(strict=True, reason="finding: with the elastic energy counted, kinetic + "
                   "potential + elastic grows by ~7% of the released potential energy for "
                   "Colagrossi-Landrini at 1/dx = 30, t = 1.5 (elastic storage 31% of it); "
                   "not yet explained (the background pressure's p_b (V0 - V) term is a candidate)")
def test_the_full_energy_budget_does_not_grow(runs):
    # Viscosity and the artificial terms only take energy out of kinetic + potential + elastic.
    assert runs["colagrossi_landrini"].metrics["energy_change"] < 0.0


def test_periodic_sides_need_a_whole_number_of_wavelengths():
    p = subprocess.run([sph_executable(), "run", "--scene", "rayleigh_taylor", "--set", "side_walls=periodic",
                        "--set", "wavelength=0.3", "--dry-run"], capture_output=True, text=True)
    assert p.returncode == 2
    assert "wavelength" in p.stderr and len(p.stderr.strip().splitlines()) == 1
