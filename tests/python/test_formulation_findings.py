"""What the comparison found for the formulations of issue 11, at sizes of a few seconds
(docs/verification/comparison.md has the runs behind each number; docs/theory.md the why).

1. Hydrostatic column at ratio 0.001, H/dx = 10, t* = 1: hu_adams and grenier hold it like
   colagrossi_landrini (pressure error 0.035-0.042 measured, within the smoothing bound
   (1 - ratio) h/H = 0.15 of the harness); rezavand_riemann's pressure drifts (0.24 measured,
   growing ~linearly in time): its pressure-jump diffusion (p_i - p_j)/Z, weighted by the
   two phases' different impedances, is not zero at rest. Asserted above that bound.
2. Rezavand et al.'s one artificial sound speed (c_light = c_heavy) at ratio 0.001: their
   formulation runs the bubble, colagrossi_landrini blows up in its first steps (4 measured),
   with the monitor's density bound off (the soft gas is compressed 4.4x at t = 0).
"""

import pytest

from studies.runner import Case, run_cases

HYDROSTATIC = {f: Case("hydrostatic", {"formulation": f, "density_ratio": 0.001, "resolution": 10,
                                       "t_end": 1.0, "output.frame_interval": 0},
                       label={"formulation": f})
               for f in ("hu_adams", "grenier", "rezavand_riemann")}
SOUND = {f: Case("rising_bubble", {"formulation": f, "density_ratio": 0.001, "resolution": 8,
                                   "sound_speed_light": 28.284271247461902, "t_end": 0.1,
                                   "monitor.max_density_deviation": float("inf"),
                                   "output.frame_interval": 0}, label={"formulation": f})
         for f in ("colagrossi_landrini", "rezavand_riemann")}
BOUND = (1 - 0.001) * 1.5 / 10  # the harness's smoothing bound (1 - ratio) h / H


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    cases = {**{("h", f): c for f, c in HYDROSTATIC.items()}, **{("s", f): c for f, c in SOUND.items()}}
    results = run_cases(list(cases.values()), tmp_path_factory.mktemp("findings"), jobs=2,
                        progress=False)
    return dict(zip(cases, results))


@pytest.mark.parametrize("formulation", ["hu_adams", "grenier"])
def test_number_density_formulations_hold_the_column_at_ratio_0_001(runs, formulation):
    r = runs[("h", formulation)]
    assert r.summary["status"] == "completed", r.summary["reason"]
    assert r.metrics["pressure_error_l2"] <= BOUND


def test_rezavand_riemann_pressure_drifts_at_rest(runs):
    r = runs[("h", "rezavand_riemann")]
    assert r.summary["status"] == "completed", r.summary["reason"]
    assert r.metrics["pressure_error_l2"] > BOUND


def test_one_sound_speed_runs_with_the_riemann_formulation_only(runs):
    cl, rz = runs[("s", "colagrossi_landrini")], runs[("s", "rezavand_riemann")]
    assert cl.summary["status"] == "unstable" and cl.summary["steps"] <= 10
    assert rz.summary["status"] == "completed", rz.summary["reason"]
