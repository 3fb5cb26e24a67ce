"""Colagrossi-Landrini reproduces the interfacial wave's frequency at a coarse resolution.

The resolution study (docs/verification/interfacial_wave.md; `python3 -m
studies interfacial-wave`) runs this case, wavelength/dx = 18 for two periods, and
finds omega below linear theory by 2.75% at density ratio 0.5 and 1.59% at 0.001;
the error shrinks monotonically with dx (to 0.87% and 0.11% at 30, and further
at 40). The runs are deterministic, so the band only has to admit platform
differences and harmless changes: 1.5 times the measured error at this
resolution. A change that moves omega by half its present discretization error
fails, and so does a wrong dispersion relation or initial mode (omega differs by
a factor 1.73 between the two ratios). Two runs in parallel, ~50 s.
"""

import pytest

from studies.runner import Case, run_cases

RESOLUTION = 18
MEASURED_ERROR = {0.5: -0.0275, 0.001: -0.0159}  # omega_error of the study at this resolution


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    ratios = list(MEASURED_ERROR)
    cases = [Case("interfacial_wave", {"formulation": "colagrossi_landrini", "density_ratio": r,
                                       "resolution": RESOLUTION, "t_end": 2}) for r in ratios]
    results = run_cases(cases, tmp_path_factory.mktemp("wave"), jobs=2, progress=False)
    return dict(zip(ratios, results))


@pytest.mark.parametrize("ratio", list(MEASURED_ERROR))
def test_colagrossi_landrini_reproduces_omega(runs, ratio):
    r = runs[ratio]
    assert r.summary["status"] == "completed", r.summary["reason"]
    m = r.metrics
    tolerance = 1.5 * abs(MEASURED_ERROR[ratio])
    assert abs(m["omega_error"]) < tolerance, (m["omega_measured"], m["omega_theory"])
    # The fit describes the signal (residual 0.4% and 1.7% of the amplitude here) and the
    # phases stay apart.
    assert m["fit_residual"] < 0.05
    assert m["mixed_fraction"] < 0.01
