"""The ablation study end to end on tiny runs (hydrostatic, H/dx = 8, t* = 0.2, a few seconds):
every registered formulation x every set whose keys the scene has, the claims table,
the heat map, the manifest; a set naming a key the scene lacks is skipped and named."""

import json

SPEC = """
description = "tiny"
scene = "hydrostatic"
[set]
t_end = 0.2
output.frame_interval = 0
[axes]
density_ratio = [0.5, 0.1]
resolution = [8]
[baseline]
xsph_epsilon = 0.0
artificial_viscosity_alpha = 0.0
density_reinit_interval = 0
[stabilisers]
none = {}
xsph = { xsph_epsilon = 0.5 }
no_such_stabiliser = { no_such_key = 1.0 }
[[variants]]
name = "mls"
set = { density_reinit_interval = 5 }
stabilisers = ["none"]
formulations = ["colagrossi_landrini", "monaghan"]
"""


def test_ablation_runs_every_formulation_and_set_and_writes_its_tables(sph, studies, tmp_path):
    spec = tmp_path / "tiny.toml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    doc = tmp_path / "doc.md"
    doc.write_text("before\n<!-- ablation:tiny -->\nold\n<!-- /ablation:tiny -->\nafter\n")
    result = studies("ablation", "--spec", spec, "--out", out, "--jobs", "2", "--quiet", "--doc", doc)
    assert "no_such_stabiliser" in result.stderr and "no_such_key" in result.stderr
    folder = out / "tiny"
    manifest = json.loads((folder / "study.json").read_text())
    formulations = [f["name"] for f in json.loads(sph("list", "--json").stdout)["formulations"]]
    assert manifest["formulations"] == formulations
    assert "no_such_stabiliser" in manifest["skipped_sets"]
    rows = json.loads((folder / "ablation.json").read_text())
    # (none, xsph) x formulations x 2 ratios, plus the variant's none x its 2 formulations x 2 ratios.
    assert len(rows) == 2 * len(formulations) * 2 + 2 * 2
    assert {r["formulation"] for r in rows if r["variant"] == "mls"} == {"colagrossi_landrini", "monaghan"}
    assert {r["stabilisers"] for r in rows} == {"none", "xsph"}
    assert all(r["status"] == "completed" for r in rows)
    claims = json.loads((folder / "claims.json").read_text())
    assert {(c["variant"], c["stabilisers"]) for c in claims} == {("default", "none"), ("default", "xsph"),
                                                                   ("mls", "none")}
    assert all(c["claim_1_both_complete_at_0.5"] == "yes" for c in claims)
    assert all(c["claim_3_cl_completes_at_0.001"] == "n/a" for c in claims)  # no 0.001 in this spec
    assert (folder / "ablation_default_resolution8.png").stat().st_size > 0
    assert (folder / "ablation_mls_resolution8.png").stat().st_size > 0
    text = doc.read_text()
    assert text.startswith("before\n") and text.endswith("after\n") and "old" not in text
    assert "| none | ok | ok |" in text  # a set x ratio matrix: every tiny run completes
    assert (tmp_path / "figures" / "ablation" / "tiny_ablation_mls_resolution8.png").stat().st_size > 0
