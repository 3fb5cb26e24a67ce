"""Formulations come from `sph list --json`, in either of its shapes, never from the studies.

`sph list --json` prints an object ({"scenes", "formulations", "kernels",
"integrators", "verification_cases"}); older builds printed the array of scenes,
whose `formulation` parameter then names the formulations. tests/python/fake_sph.py
prints the object form (with extra formulations when asked) around the real sph.
"""

import json

import pytest

from studies import plots
from studies.scenes import formulation_names, parse_listing, registry
from studies.specs import SpecError, load_spec

EXTRA = ["hu_adams", "grenier", "rezavand_riemann"]


def test_this_sph_registers_the_papers_two_formulations(sph):
    reg = registry()
    assert {"monaghan", "colagrossi_landrini"} <= set(reg.formulation_names())
    assert "hydrostatic" in reg.scenes and reg.scenes["hydrostatic"].has("formulation")
    assert {"verlet", "rk4"} <= {i["name"] for i in reg.integrators}


def test_both_shapes_of_the_listing_give_one_registry(sph):
    data = json.loads(sph("list", "--json").stdout)
    scenes = data["scenes"] if isinstance(data, dict) else data
    old = parse_listing(scenes)  # the array of scenes alone
    choices = next(p["choices"] for p in scenes[0]["parameters"] if p["key"] == "formulation")
    assert old.formulation_names() == choices
    new = parse_listing({"scenes": scenes,
                         "formulations": [{"name": n, "description": "d"} for n in [*choices, *EXTRA]],
                         "kernels": [{"name": "wendland_c2", "support_factor": 2.0}],
                         "integrators": [], "verification_cases": [{"name": "operators"}]})
    assert new.scenes == old.scenes
    assert new.formulation_names() == [*choices, *EXTRA]  # the solver's order, not sorted
    assert [k["name"] for k in new.kernels] == ["wendland_c2"]
    assert new.verification_cases == [{"name": "operators"}]
    with pytest.raises(ValueError, match="expected an array of scenes or an object"):
        parse_listing({"scene": []})


def test_a_spec_without_formulations_runs_every_registered_one(fake_sph):
    fake_sph.set(listing="object", formulations=",".join(EXTRA))
    names = formulation_names()
    assert names[-3:] == EXTRA and {"monaghan", "colagrossi_landrini"} <= set(names)

    everything = load_spec("hydrostatic", {"scene": "hydrostatic", "axes": {"resolution": [8, 10]}})
    everything.resolve_formulations(names)
    cases = everything.cases({})
    assert [c.label["formulation"] for c in cases] == names * 2  # formulation varies fastest
    assert all(c.sets["formulation"] == c.label["formulation"] for c in cases)

    subset = load_spec("hydrostatic", {"scene": "hydrostatic", "formulations": ["grenier"],
                                       "axes": {"resolution": [8]}})
    subset.resolve_formulations(names)
    assert [c.label["formulation"] for c in subset.cases({})] == ["grenier"]

    stability = load_spec("stability", {"scene": "hydrostatic",
                                        "sweeps": [{"name": "a", "axes": {"cfl": [0.1]}}]})
    stability.resolve_formulations(names)
    assert stability.formulations == names

    ladder = {"scene": "hydrostatic", "metric": "m", "resolution_key": "resolution",
              "ladder": [8, 10, 12, 16], "axes": {"kernel": ["cubic_spline"]}}
    convergence = load_spec("convergence", ladder)
    convergence.resolve_formulations(names)
    assert list(convergence.axes) == ["formulation", "kernel"]
    assert convergence.axes["formulation"] == names
    fixed = load_spec("convergence", {**ladder, "set": {"formulation": "monaghan"}})
    fixed.resolve_formulations(names)
    assert "formulation" not in fixed.axes

    with pytest.raises(SpecError, match="formulation 'sph_classic' is not registered"):
        load_spec("hydrostatic", {"scene": "hydrostatic", "formulations": ["sph_classic"],
                                  "axes": {"resolution": [8]}}).resolve_formulations(names)


def test_a_study_runs_through_the_object_listing(fake_sph, studies, tmp_path):
    fake_sph.set(listing="object")
    spec = tmp_path / "tiny.toml"
    spec.write_text('scene = "hydrostatic"\n[set]\nt_end = 0.1\noutput.frame_interval = 0\n'
                    '[axes]\nresolution = [8]\n')
    studies("hydrostatic", "--spec", spec, "--out", tmp_path / "out", "--quiet")
    manifest = json.loads((tmp_path / "out" / "tiny" / "study.json").read_text())
    assert manifest["formulations"] == formulation_names()
    table = (tmp_path / "out" / "tiny" / "hydrostatic.csv").read_text().splitlines()
    assert [line.split(",")[0] for line in table[1:]] == formulation_names()


def test_each_formulation_has_its_own_style_by_its_place_in_the_registry(monkeypatch):
    names = ["colagrossi_landrini", "monaghan", *EXTRA]
    monkeypatch.setattr(plots, "_registered", lambda: names)
    styles = [plots.formulation_style(n) for n in names]
    assert len({s.colour for s in styles}) == len(names)
    assert len({(s.marker, s.linestyle) for s in styles}) == len(names)
    assert styles[0].label.startswith("Colagrossi-Landrini")  # the paper's two keep nicer names
    assert [s.label for s in styles[2:]] == EXTRA
    assert [plots.formulation_style(n) for n in names] == styles  # the same in every figure
    assert plots.formulation_style("not_registered").label == "not_registered"
