"""`python3 -m studies compare`: every registered formulation on every spec of the study, at
sizes of a fraction of a second a run (what is tested is the study's machinery: one row per
formulation and point, the verdict, the error against its reference, the cost columns, the
table across the specs, and that a rerun runs nothing), not physics: that is
docs/verification/comparison.md.
"""

import csv
import json

import pytest

from studies.scenes import formulation_names

# spec -> options that make it tiny (each run well under a second on the lattice it starts on)
TINY = {
    "hydrostatic": ["--axis", "resolution=8", "--axis", "density_ratio=0.5,0.001", "--set", "t_end=0.05"],
    "interfacial_wave": ["--axis", "resolution=18", "--axis", "density_ratio=0.5", "--set", "t_end=0.05"],
    "rising_bubble": ["--axis", "resolution=5", "--axis", "density_ratio=0.5", "--set", "t_end=0.1"],
    "rayleigh_taylor": ["--axis", "resolution=10", "--set", "t_end=0.05"],
    "static_drop": ["--axis", "resolution=5", "--set", "t_end=0.05"],
    "hysing": ["--axis", "resolution=4", "--set", "t_end=0.05"],
    "sound_speed": ["--axis", "resolution=5", "--set", "t_end=0.02"],
}


@pytest.fixture(scope="module")
def compare(tmp_path_factory, sph):
    from studies.__main__ import main

    out = tmp_path_factory.mktemp("compare") / "results"
    for spec, options in TINY.items():
        assert main(["compare", "--spec", spec, "--out", str(out), "--jobs", "2", "--quiet",
                     *options]) == 0
    return out


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_every_spec_has_one_row_per_registered_formulation_and_point(compare):
    registered = formulation_names()
    from studies.specs import spec_names

    assert set(spec_names("compare")) == set(TINY)
    for spec in TINY:
        cells = rows(compare / spec / "cells.csv")
        manifest = json.loads((compare / spec / "study.json").read_text())
        assert len(cells) == manifest["cases"]
        assert {r["formulation"] for r in cells} == set(registered)
        for r in cells:
            assert r["verdict"] == "completed" or r["verdict"].startswith(r["status"])
            assert int(r["particle_steps"]) == int(r["particles"]) * int(r["steps"])
            assert float(r["wall_seconds"]) > 0
        assert (compare / spec / "verdicts.png").stat().st_size > 5_000


def test_errors_are_measured_against_the_right_reference(compare):
    hydro = rows(compare / "hydrostatic" / "cells.csv")
    assert all(r["error_metric"] == "pressure_error_l2" for r in hydro)
    # The bubble has no exact answer: its error is the difference from colagrossi_landrini's
    # centroid rise at the same point, zero for colagrossi_landrini itself.
    bubble = rows(compare / "rising_bubble" / "cells.csv")
    cl = [r for r in bubble if r["formulation"] == "colagrossi_landrini"]
    assert cl and all(float(r["error"]) == 0.0 for r in cl if r["error"])
    sound = rows(compare / "sound_speed" / "cells.csv")
    assert {float(r["sound_speed_light"]) for r in sound} == {400.0, 28.284271247461902}


def test_the_table_across_the_specs_and_a_rerun_that_runs_nothing(compare):
    from studies.__main__ import main

    total = sum(len(rows(compare / spec / "cells.csv")) for spec in TINY)
    assert len(rows(compare / "comparison.csv")) == total
    summaries = sorted(compare.glob("*/runs/*/summary.json"))
    before = [p.stat().st_mtime_ns for p in summaries]
    assert main(["compare", "--spec", "static_drop", "--out", str(compare), "--jobs", "2",
                 "--quiet", *TINY["static_drop"]]) == 0
    assert [p.stat().st_mtime_ns for p in summaries] == before
