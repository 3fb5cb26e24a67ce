"""No-slip dummy walls against an exact profile: plane Poiseuille flow started from rest
(scene `poiseuille`, periodic in x, one fluid, Re = 10), at t_star = t nu/H^2 = 0.2."""

import json

import numpy as np
import pytest

from studies.frames import frame_index, read_frame

T_STAR, RE, H_OVER_DX = 0.2, 10.0, 2.0
COARSE, FINE = 20, 40  # H/dx


def morris_lattice_bias(h_over_dx: float) -> float:
    """Relative error of the solver's Morris viscous term (Wendland C2, eta^2 = 0.01 h^2) for a
    quadratic field on the infinite square lattice: sum_j V F r^2/(r^2 + eta^2) (u_i - u_j) against
    the exact Laplacian. It does not depend on dx at fixed h/dx (docs/verification/operators.md:
    -1.53e-2 at h/dx = 1.98); the steady Poiseuille profile is quadratic, so away from the walls
    the SPH flow is that of a viscosity nu (1 + bias)."""
    h, n = h_over_dx, int(2 * h_over_dx) + 2
    a, b = (g.ravel().astype(float) for g in np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1)))
    r = np.hypot(a, b)
    keep = (r > 0) & (r < 2 * h)
    r, b = r[keep], b[keep]
    F = 7 / (4 * np.pi * h ** 4) * (-5 * (1 - r / (2 * h)) ** 3)  # (dW/dr)/r, dx = 1
    return float(-np.sum(F * r * r / (r * r + 0.01 * h * h) * b * b) - 1)


def start_up(y, t, nu, f):
    """u(y, t) from rest, H = 1: the steady parabola minus its decaying Fourier modes."""
    u = f / (2 * nu) * y * (1 - y)
    for n in range(1, 200, 2):
        u = u - 4 * f / (nu * np.pi ** 3 * n ** 3) * np.sin(n * np.pi * y) * np.exp(-(n * np.pi) ** 2 * nu * t)
    return u


# `full` adds the stress's transpose part, zero for one fluid in the continuum; at the dummy walls
# it reads the wall particles' extrapolated velocity gradient, which must leave every bound below
# as it is (measured at 1/dx = 40: velocity_error_l2 0.0067270 with both).
@pytest.fixture(scope="module", params=["laplacian", "full"])
def runs(request, sph, tmp_path_factory):
    out = {}
    for resolution in (COARSE, FINE):
        d = tmp_path_factory.mktemp("poiseuille") / f"r{resolution}"
        sph("run", "--scene", "poiseuille", "--set", "wall_model=dummy", "--set", f"resolution={resolution}",
            "--set", f"viscous_stress={request.param}",
            "--set", f"reynolds={RE}", "--set", f"h_over_dx={H_OVER_DX}", "--set", f"t_end={T_STAR}",
            "--set", f"output.frame_interval={T_STAR}", "--threads", 1, "--out", d, "--quiet")
        s = json.loads((d / "summary.json").read_text())
        assert s["status"] == "completed", s["reason"]
        assert s["wall_crossings"] == 0
        t, path = frame_index(d)[-1]
        f = read_frame(path)
        out[resolution] = (s["metrics"], t, f["y"], f["velocity"][:, 0])
    return out


def errors(run, resolution, nu_factor):
    """rms of u - u_exact over every particle and over the row next to each wall (u_max = 1)."""
    _, t, y, u = run
    nu = 1 / RE
    d = u - start_up(y, t, nu * nu_factor, 8 * nu)
    wall = (y < 1 / resolution) | (y > 1 - 1 / resolution)
    return np.sqrt(np.mean(d ** 2)), np.sqrt(np.mean(d[wall] ** 2))


def test_poiseuille_start_up_converges_to_the_exact_profile(runs):
    # Two error sources at fixed h/dx: the Morris term's lattice bias (a constant, computed here,
    # -1.51 % at h/dx = 2) and the discretisation, second order in dx for Wendland C2 at this h/dx
    # (operators.md: lattice moments and smoothing both O(h^2) for smooth fields). Against the
    # exact profile of the biased viscosity only the second remains. Measured (dummy walls,
    # 1/dx = 14, 20, 28, 40, 56): 0.0097, 0.0044, 0.0020, 0.0009, 0.0005 (orders 2.2-2.3 up to 40);
    # mirror walls 0.0098, 0.0047, 0.0023, 0.0010, 0.0005.
    bias = morris_lattice_bias(H_OVER_DX)
    assert -0.016 < bias < -0.014
    (e_coarse, w_coarse), (e_fine, w_fine) = (errors(runs[r], r, 1 + bias) for r in (COARSE, FINE))
    order = np.log(e_coarse / e_fine) / np.log(FINE / COARSE)
    assert order >= 1.5, (e_coarse, e_fine, order)  # expected 2; 1.5 leaves room for the walls
    # The rows next to the walls carry the no-slip condition: the dummy particles' velocity is
    # the Shepard average of eq. 22 over a kernel support (first order in h at the wall), so this
    # error converges more slowly: measured order 1.5 (0.0115 -> 0.0040; mirror walls 2.0).
    wall_order = np.log(w_coarse / w_fine) / np.log(FINE / COARSE)
    assert wall_order >= 1.0, (w_coarse, w_fine, wall_order)
    assert w_fine <= 0.01  # 1 % of u_max at the wall rows, 1/dx = 40 (measured 0.0040)


def test_poiseuille_fine_run_within_its_derived_bound(runs):
    # Against the physical profile (the scene's metric): the bias's own effect on the profile
    # (computed from the exact solutions of nu and nu (1 + bias)) plus the discretisation error of
    # the fine run, bounded from the coarse one at the lowest accepted order 1.5. A wall that
    # slipped by a fixed fraction of dx, or not at all, would exceed it.
    bias = morris_lattice_bias(H_OVER_DX)
    metrics, t, y, _ = runs[FINE]
    nu = 1 / RE
    floor = np.sqrt(np.mean((start_up(y, t, nu * (1 + bias), 8 * nu) - start_up(y, t, nu, 8 * nu)) ** 2))
    e_coarse, _ = errors(runs[COARSE], COARSE, 1 + bias)
    bound = floor + e_coarse * (COARSE / FINE) ** 1.5
    assert metrics["exact_profile"] == "start-up series"
    assert metrics["velocity_error_l2"] <= bound, (metrics["velocity_error_l2"], floor, bound)
    # The flow stays parallel: u_y is round-off and acoustic noise (measured 2e-5 u_max).
    assert metrics["normal_velocity_max"] <= 1e-3
