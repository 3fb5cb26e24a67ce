"""The seed paper's three claims on its rising bubble, in the paper's own configuration
(scene default `configuration = paper`: inviscid, XSPH, no artificial viscosity, no
density re-initialisation), at a coarse resolution (R/dx = 8).

What each claim says, what is asserted and why (docs/verification/rising_bubble.md has
the runs behind the numbers in the comments):

1. ratio 0.5: both formulations run; Monaghan's interface "shows large oscillations"
   and the evolution is "affected by an unphysical numerical surface tension".
   Asserted: both complete; the numerical surface tension is there, at the two scales
   it acts on: a void layer between the phases (the median distance to the nearest
   particle of the other phase is larger for Monaghan: eq. 8's repulsive interface
   term, docs/theory.md) and a shorter interface (a surface tension does work
   against the stretching of the interface, so the interface grows less); the "large
   oscillations" are not reproduced: at scales between the kernel support and the
   bubble radius (studies/interface_scale.py) Monaghan's interface oscillates less
   than Colagrossi-Landrini's. These are comparisons of the two formulations on
   the same case; they need no tolerance.
2. ratio 0.1: Monaghan's run "becomes unstable soon"; the new formulation runs on.
   Asserted: Monaghan's run is stopped by the stability monitor (a bound of the
   flow, per phase: Mach 1 or a 20% density deviation of the particle's own phase)
   while Colagrossi-Landrini completes; with the density bound lifted Monaghan's run
   still blows up (a light particle beyond Mach 1 of its own phase), so the verdict
   is the flow's, not the bound's. With the stabilisers that the paper does not use
   (configuration = stabilised) Monaghan's run gets past t* = 1: they change the
   verdict (docs/verification/ablation.md). So does the time step, which the paper
   does not state: with CFL 0.1 instead of the scene's 0.25 Monaghan's run also gets
   past t* = 1 (seven times the t* = 0.14 at which it fails with 0.25), the explicit
   step's stability limit on eq. 8's interface force (docs/verification/rising_bubble.md).
3. ratio 0.001: the new formulation "can be arbitrarily prolonged in time": it
   completes to t* = 6.325 (Fig. 4's last time), the bubble rises (its centroid by
   more than one radius: it starts 3R below the interface and buoyancy is the only
   force) and pushes the interface on the axis up (by more than two spacings, the
   resolution of that measurement).
"""

import math

import pytest

from studies.interface_scale import frame_oscillation, contour_lines, colour_field
from studies.frames import nearest_frame
from studies.runner import Case, run_cases

RESOLUTION = 8
DX = 1.0 / RESOLUTION
BOX = (0.0, 3.0, 0.0, 10.0)  # the half tank, in R
FIG2_TIME = 4.427


def case(formulation, ratio, **extra):
    return Case("rising_bubble", {"formulation": formulation, "density_ratio": ratio,
                                  "resolution": RESOLUTION, "output.frame_interval": 0, **extra},
                label={"formulation": formulation, "density_ratio": ratio})


CASES = {
    ("monaghan", 0.5): case("monaghan", 0.5, **{"output.frame_interval": 0.6325}),
    ("colagrossi_landrini", 0.5): case("colagrossi_landrini", 0.5, **{"output.frame_interval": 0.6325}),
    ("monaghan", 0.1): case("monaghan", 0.1, t_end=1.0),
    ("monaghan", 0.1, "no density bound"): case("monaghan", 0.1, t_end=1.0,
                                                **{"monitor.max_density_deviation": "inf"}),
    ("monaghan", 0.1, "stabilised"): case("monaghan", 0.1, t_end=1.0, configuration="stabilised"),
    ("monaghan", 0.1, "cfl 0.1"): case("monaghan", 0.1, t_end=1.0, cfl=0.1),
    ("colagrossi_landrini", 0.1): case("colagrossi_landrini", 0.1, t_end=1.0),
    ("colagrossi_landrini", 0.001): case("colagrossi_landrini", 0.001),
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    keys = list(CASES)
    results = run_cases([CASES[k] for k in keys], tmp_path_factory.mktemp("bubble"), jobs=2,
                        progress=False)
    return dict(zip(keys, results))


def interface_length(frame) -> float:
    import numpy as np

    light = np.asarray(frame["phase"]) > 0.5
    gx, gy, colour = colour_field(np.asarray(frame["x"]), np.asarray(frame["y"]),
                                  np.full(len(light), DX * DX), light, DX, 2.0 * DX, BOX)
    return sum(float(np.hypot(*np.diff(line, axis=0).T).sum()) for line in contour_lines(gx, gy, colour))


def test_the_default_is_the_papers_configuration(runs):
    scene = (runs[("colagrossi_landrini", 0.001)].directory / "scene.toml").read_text()
    assert "configuration = 'paper'" in scene
    assert "artificial_viscosity_alpha = 0.0" in scene
    assert "density_reinit_interval = 0" in scene


def test_ratio_0_5_both_complete_and_monaghan_shows_numerical_surface_tension(runs):
    m, cl = runs[("monaghan", 0.5)], runs[("colagrossi_landrini", 0.5)]
    assert m.summary["status"] == "completed", m.summary["reason"]
    assert cl.summary["status"] == "completed", cl.summary["reason"]
    # The void layer (exactly 1 dx for both on the initial lattice).
    assert m.metrics["interface_gap_mean"] > cl.metrics["interface_gap_mean"]
    # At the paper's Fig. 2 time: the interface has grown less for Monaghan (both start
    # from the same lattice, so the same initial length).
    (t0m, f0m), (t0c, f0c) = nearest_frame(m.directory, 0.0), nearest_frame(cl.directory, 0.0)
    (tm, fm), (tc, fc) = nearest_frame(m.directory, FIG2_TIME), nearest_frame(cl.directory, FIG2_TIME)
    assert abs(tm - FIG2_TIME) < 0.01 and abs(tc - FIG2_TIME) < 0.01
    assert interface_length(f0m) == pytest.approx(interface_length(f0c))
    assert interface_length(fm) - interface_length(f0m) < interface_length(fc) - interface_length(f0c)
    # "Large oscillations": not reproduced at the scales above the kernel support.
    a_m, a_cl = (frame_oscillation(f, DX, BOX, 1.0) for f in (fm, fc))
    assert math.isfinite(a_m) and math.isfinite(a_cl)
    assert a_m < a_cl


def test_ratio_0_1_monaghan_fails_and_colagrossi_landrini_runs_on(runs):
    m = runs[("monaghan", 0.1)]
    assert m.summary["status"] == "unstable"
    unbounded = runs[("monaghan", 0.1, "no density bound")]
    assert unbounded.summary["status"] == "unstable"
    assert "Mach" in unbounded.summary["reason"] or "non-finite" in unbounded.summary["reason"]
    cl = runs[("colagrossi_landrini", 0.1)]
    assert cl.summary["status"] == "completed", cl.summary["reason"]
    stabilised = runs[("monaghan", 0.1, "stabilised")]
    assert stabilised.summary["status"] == "completed", stabilised.summary["reason"]
    smaller_step = runs[("monaghan", 0.1, "cfl 0.1")]
    assert smaller_step.summary["status"] == "completed", smaller_step.summary["reason"]


def test_ratio_0_001_colagrossi_landrini_completes_and_the_bubble_rises(runs):
    r = runs[("colagrossi_landrini", 0.001)]
    assert r.summary["status"] == "completed", r.summary["reason"]
    assert r.summary["t_end_reached"] == pytest.approx(6.325)
    m = r.metrics
    assert m["centroid_rise"] > 1.0
    assert m["interface_on_axis_max"] > m["interface_initial"] + 2 * DX
    d = r.diagnostics()
    assert d["y_centroid"][-1] > d["y_centroid"][0]
