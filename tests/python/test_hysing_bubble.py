"""Hysing et al. (2009) test case 1 at the coarsest level of the resolution study (R/dx = 8).

docs/verification/viscosity.md has the study behind the tolerance: the centroid
at t = 3 against MooNMD's 1.0818, at R/dx = 8, 12 and 16, both formulations.
"""

import tomllib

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


@pytest.fixture(scope="module")
def h2_runs(tmp_path_factory):
    """Case 1 at R/dx = 8, h = 2 dx: MLS every step and every 20 steps, and every step with twice
    the sound speed (to t = 1.6: past the peak and the modulation's window)."""
    base = {"test_case": 1, "resolution": 8, "h_over_dx": 2.0, "output.frame_interval": 0}
    cases = [Case("hysing_bubble", {**base, "density_reinit_interval": 1}),
             Case("hysing_bubble", {**base, "density_reinit_interval": 20}),
             Case("hysing_bubble", {**base, "density_reinit_interval": 1, "sound_speed_heavy": 28.0,
                                    "t_end": 1.6})]
    runs = run_cases(cases, tmp_path_factory.mktemp("hysing_h2"), jobs=2, progress=False)
    for r in runs:
        assert r.summary["status"] == "completed", r.summary["reason"]
    return runs


def test_re_initialising_every_step_lowers_the_peak_rise_velocity(h2_runs):
    # viscosity.md, "Case 1: the peak and the density re-initialisation": at h = 2 dx the
    # peak's excess over MooNMD's 0.2417 is +4.30% with MLS every 20 steps and +2.41% every
    # step at R/dx = 8, and so at 12 and 16 (+4.34 / +2.06%, +3.93 / +1.92%). The finding is
    # the direction, seen at three resolutions and two CFL numbers; the test asserts it,
    # not the size.
    every_step, every_20, _ = h2_runs
    reference = every_step.metrics["reference_rise_velocity_max"]
    assert every_step.metrics["rise_velocity_max"] - reference < every_20.metrics["rise_velocity_max"] - reference


# The mode's period against 2 H / c: the bubble shifts it (viscosity.bubble_period_shift, the
# Rayleigh quotient of the column with the bubble's compressibility and density averaged across
# the width: +3.5% at both sound speeds here), and the spectrum is read on a grid of an eighth
# of its 1 Hz bin (a 1 s window), 0.125 T of the period.
SPECTRUM_GRID_HZ = 1.0 / 8
# The modulation's rms at twice the sound speed over that at the default: 0.5 if its amplitude
# goes as the Mach number (an acoustic response), 1 if compressibility does not drive it; the
# bound is halfway.
SOUND_SPEED_RMS_RATIO = 0.75


def test_the_remaining_peak_excess_is_the_tanks_acoustic_mode(h2_runs):
    # viscosity.md, "Case 1: the remaining peak is the tank's acoustic mode": u - u_MooNMD
    # oscillates with the period 2 H / c of the column closed at both ends, its amplitude
    # falls as c rises, and the peak's excess is its crest: averaged over one period (MooNMD's
    # series the same way), the peak is within half a percent where the raw one is +2.4%.
    from studies import viscosity

    every_step, _, twice_c = h2_runs
    ref = viscosity.moonmd_series(1)
    found = {}
    for run, c in ((every_step, 14.0), (twice_c, 28.0)):
        with open(run.directory / "scene.toml", "rb") as f:
            scene = tomllib.load(f)
        assert scene["sound_speed_heavy"] == pytest.approx(c, rel=1e-3)
        d = run.diagnostics()
        period, rms = viscosity.modulation(d["t"], d["rise_velocity"], ref["t"], ref["rise_velocity"])
        column = viscosity.column_period(c)
        shift = viscosity.bubble_period_shift(c, scene["sound_speed_light"], scene["density_ratio"])
        assert abs(period / column - 1) <= abs(shift) + SPECTRUM_GRID_HZ * column
        found[c] = (d, rms)
    assert found[28.0][1] < SOUND_SPEED_RMS_RATIO * found[14.0][1]
    # The crest: a maximum sampled on a modulation of rms sigma lies up to sqrt(2) sigma above
    # the flow's own; averaging over the period must remove at least sigma of the excess.
    d, rms = found[14.0]
    u_ref_max = float(ref["rise_velocity"].max())
    raw = float(d["rise_velocity"].max()) / u_ref_max - 1
    averaged = viscosity.period_mean_peak_error(d["t"], d["rise_velocity"], ref["t"], ref["rise_velocity"],
                                                viscosity.column_period(14.0))
    assert raw - averaged >= rms / u_ref_max
