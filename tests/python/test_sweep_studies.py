"""Every sweep study runs its ready spec end to end (tiny settings): cases, tables, figures,
the manifest, and the report that collects them.

The specs' own values are the studies' (docs/verification/*.md); here --axis and
--set shrink them to runs of a fraction of a second, so what is tested is the
study's machinery and its analysis (every table and figure it writes), not physics.
"""

import csv
import json

import pytest

# study, spec, options that make it small, the tables and figures it must write
STUDIES = {
    "hydrostatic": ("hydrostatic", "density_ratio", ["--axis", "resolution=8", "--axis",
                                                     "density_ratio=0.5,0.1", "--set", "t_end=0.3"],
                    ["hydrostatic.csv"], []),
    "rising-bubble stability": ("rising-bubble", "stability",
                                ["--axis", "resolution=5", "--axis", "density_ratio=0.5,0.1",
                                 "--set", "t_end=0.3"], ["stability.csv"], []),
    "rising-bubble figures": ("rising-bubble", "figures", ["--set", "resolution=5", "--set", "t_end=0.3"],
                              ["figures_runs.csv"],
                              ["fig2_ratio0.5_t4.427.png", "fig3_ratio0.1_t0.127.png",
                               "fig3_ratio0.1_last.png", "fig4_ratio0.001_both_t6.325.png",
                               "fig4_ratio0.001_monaghan.png", "probes.png"]),
    "interfacial-wave": ("interfacial-wave", "frequency",
                         ["--axis", "resolution=18", "--axis", "density_ratio=0.5", "--set", "t_end=1"],
                         ["interfacial_wave.csv", "band.csv"], ["omega_error.png"]),
    "rayleigh-taylor": ("rayleigh-taylor", "fingers",
                        ["--axis", "resolution=10", "--axis", "side_walls=free_slip", "--set", "t_end=1"],
                        ["fingers.csv"], ["snapshots_free_slip_n10.png", "fingers_free_slip.png"]),
    "surface-tension square": ("surface-tension", "square",
                               ["--set", "resolution=6", "--set", "t_end=0.3"],
                               ["square.csv"], ["square_deformation.png"]),
    "viscosity reynolds": ("viscosity", "reynolds",
                           ["--axis", "reynolds=100,inf", "--set", "resolution=5", "--set", "t_end=0.4"],
                           ["reynolds_ratio0.1_resolution5_t_end0.4.csv"],
                           ["reynolds_ratio0.1_resolution5_t_end0.4_probes.png",
                            "reynolds_ratio0.1_resolution5_t_end0.4_t0.400.png"]),
    "viscosity hysing": ("viscosity", "hysing", ["--axis", "resolution=4", "--set", "t_end=0.3"],
                         ["hysing_case1.csv"], ["hysing_case1_probes.png", "hysing_case1_shape_t3.png"]),
    # Frames between t = 0 and the end: the shape history too.
    "viscosity hysing case 2 top": ("viscosity", "hysing_case2_top",
                                    ["--axis", "resolution=4", "--axis", "h_over_dx=1.5", "--set", "t_end=0.1",
                                     "--set", "output.frame_interval=0.05"],
                                    ["hysing_case2.csv"], ["hysing_case2_shapes.png"]),
}


@pytest.mark.parametrize("name", list(STUDIES))
def test_a_sweep_study_writes_its_tables_figures_and_manifest(sph, studies, tmp_path, name):
    study, spec, options, tables, figures = STUDIES[name]
    out = tmp_path / "results" / study
    studies(study, "--spec", spec, "--out", out, "--jobs", "2", "--quiet", *options)
    folder = out / spec
    manifest = json.loads((folder / "study.json").read_text())
    assert manifest["status"] == "done" and manifest["study"] == study
    for flag, value in zip(options[::2], options[1::2]):  # the command regenerates these results
        assert f"{flag} {value}" in manifest["command"]
    for table in tables:
        with open(folder / table) as f:
            rows = list(csv.DictReader(f))
        assert rows, table
        if table != "band.csv":  # one row per run
            assert all(r["status"] for r in rows) and len(rows) == manifest["cases"]
            assert {r["formulation"] for r in rows} == set(manifest["formulations"])
        assert table.replace(".csv", ".md") in {t["file"] for t in manifest["tables"]}
    for figure in figures:
        assert (folder / figure).stat().st_size > 5_000, figure
        assert figure in {f["file"] for f in manifest["figures"]}
    report = tmp_path / "report.md"
    studies("report", "--results", tmp_path / "results", "--out", report)
    text = report.read_text()
    assert f"### {spec}: " in text and manifest["command"] in text
