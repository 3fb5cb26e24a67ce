"""Hysing et al. (2009) test case 1 at the coarsest level of the resolution study (R/dx = 8).

docs/verification/viscosity.md has the study behind the tolerance: the centroid
at t = 3 against MooNMD's 1.0818, at R/dx = 8, 12 and 16, both formulations.
"""

import pytest

from studies.runner import Case, run_cases

REFERENCE_Y_CENTROID_T3 = 1.0818  # MooNMD, verification/references/data/hysing2009_benchmark_scalars.csv
# Colagrossi-Landrini, relative error of y_c(t = 3): +0.76% (R/dx = 8), +1.36% (12),
# +0.92% (16), +1.1% (24, one extra run): a ~1% offset that does not shrink over
# this range (the three reference groups agree within 0.2%; the sound speed moves
# it by ~0.4%). 1.5% (0.016, half a particle spacing at R/dx = 8) holds at every
# level of the study.
TOLERANCE = 0.015


# With viscous_stress = full (the Newtonian stress's part at the viscosity jump) the offset
# is +0.40%, +0.83%, +0.67% at R/dx = 8, 12, 16 (viscosity.md): the same tolerance holds. With
# dummy-particle walls (the wall particles' velocity gradient extrapolated) +0.36% at R/dx = 8:
# the walls are 0.5 and 1.5 from the bubble, so the wall model must not move it beyond the same.
@pytest.fixture(scope="module", params=[("laplacian", "mirror"), ("full", "mirror"), ("full", "dummy")],
                ids=lambda p: "-".join(p))
def run(request, tmp_path_factory):
    stress, walls = request.param
    case = Case("hysing_bubble", {"test_case": 1, "resolution": 8, "output.frame_interval": 0,
                                  "viscous_stress": stress, "wall_model": walls})
    return run_cases([case], tmp_path_factory.mktemp("hysing"), jobs=1, progress=False)[0]


def test_case_1_coarsest_centroid_at_t3_is_within_the_study_tolerance(run):
    assert run.summary["status"] == "completed", run.summary["reason"]
    m = run.metrics
    assert m["benchmark_parameters"] is True
    assert m["reference_y_centroid_t3"] == REFERENCE_Y_CENTROID_T3
    assert abs(m["y_centroid_t3"] - REFERENCE_Y_CENTROID_T3) / REFERENCE_Y_CENTROID_T3 < TOLERANCE


def test_bad_test_case_is_rejected_naming_the_key(sph):
    proc = sph("run", "--scene", "hysing_bubble", "--set", "test_case=3", "--dry-run", check=False)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "test_case" in proc.stderr


def test_re_initialising_every_step_lowers_the_peak_rise_velocity(tmp_path):
    # viscosity.md, "Case 1: the peak and the density re-initialisation": at h = 2 dx the
    # peak's excess over MooNMD's 0.2417 is +4.30% with MLS every 20 steps and +2.41% every
    # step at R/dx = 8, and so at 12 and 16 (+4.34 / +2.06%, +3.93 / +1.92%). The finding is
    # the direction, seen at three resolutions and two CFL numbers; the test asserts it,
    # not the size.
    cases = [Case("hysing_bubble", {"test_case": 1, "resolution": 8, "h_over_dx": 2.0,
                                    "density_reinit_interval": n, "output.frame_interval": 0})
             for n in (1, 20)]
    every_step, every_20 = run_cases(cases, tmp_path, jobs=2, progress=False)
    for r in (every_step, every_20):
        assert r.summary["status"] == "completed", r.summary["reason"]
    reference = every_step.metrics["reference_rise_velocity_max"]
    assert every_step.metrics["rise_velocity_max"] - reference < every_20.metrics["rise_velocity_max"] - reference
