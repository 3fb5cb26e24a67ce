"""The command-line contract of DESIGN.md: list, run (files, exit codes), bad input."""

import json

import numpy as np
import pytest


def test_list_shows_scenes_parameters_defaults_and_units(sph):
    out = sph("list").stdout
    assert "hydrostatic" in out
    assert "density_ratio" in out and "default 0.5" in out
    catalogue = json.loads(sph("list", "--json").stdout)
    hydro = next(s for s in catalogue["scenes"] if s["name"] == "hydrostatic")
    keys = {p["key"]: p for p in hydro["parameters"]}
    # The scene's choices are the registry's formulations, described in the same listing.
    formulations = [f["name"] for f in catalogue["formulations"]]
    assert formulations[:2] == ["colagrossi_landrini", "monaghan"]
    assert keys["formulation"]["choices"] == formulations
    for f in catalogue["formulations"]:
        assert f["description"] and f["equations"] and f["reference"]
    assert [k["name"] for k in catalogue["kernels"]] == keys["kernel"]["choices"]
    assert [i["name"] for i in catalogue["integrators"]] == keys["integrator"]["choices"]
    assert {c["name"] for c in catalogue["verification_cases"]} >= {"hydrostatic", "operators"}
    assert keys["resolution"]["default"] == 40
    assert "derived" in keys["sound_speed_heavy"]


def test_run_writes_the_result_folder(sph, tmp_path):
    out = tmp_path / "run"
    sph("run", "--scene", "hydrostatic", "--set", "resolution=12", "--set", "t_end=1",
        "--set", "output.frame_interval=0.5", "--out", out, "--quiet")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed"
    assert summary["reason"] == ""
    assert summary["t_end_reached"] == pytest.approx(1.0)
    assert summary["particles"] == 144
    assert summary["formulation"] == "colagrossi_landrini"
    for key in ("steps", "wall_seconds", "metrics"):
        assert key in summary
    for key in ("pressure_error_l2", "pressure_error_max", "max_speed", "interface_drift"):
        assert np.isfinite(summary["metrics"][key])

    header = (out / "diagnostics.csv").read_text().splitlines()[0].split(",")
    for column in ("step", "t", "t_star", "dt", "kinetic_energy", "kinetic_energy_heavy",
                   "kinetic_energy_light", "max_speed", "max_density_deviation_heavy",
                   "max_density_deviation_light", "interface_height"):
        assert column in header
    data = np.genfromtxt(out / "diagnostics.csv", delimiter=",", names=True)
    assert data["t_star"][0] == 0 and data["t_star"][-1] == pytest.approx(1.0)
    assert np.all(np.diff(data["t"]) > 0)

    scene = (out / "scene.toml").read_text()
    assert "scene = 'hydrostatic'" in scene and "resolution = 12" in scene
    assert "sound_speed_light" in scene  # derived defaults are written out
    assert (out / "frames" / "frames.pvd").exists()


def test_scene_toml_repeats_the_run_exactly(sph, tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    sph("run", "--scene", "hydrostatic", "--set", "resolution=10", "--set", "t_end=0.5",
        "--set", "density_ratio=0.2", "--out", first, "--quiet")
    sph("run", first / "scene.toml", "--out", second, "--quiet", "--threads", "1")
    a = json.loads((first / "summary.json").read_text())
    b = json.loads((second / "summary.json").read_text())
    assert a["metrics"] == b["metrics"] and a["steps"] == b["steps"]
    assert (first / "scene.toml").read_text() == (second / "scene.toml").read_text()


@pytest.mark.parametrize("args, message", [
    (["--set", "resoluton=20"], "resoluton: unknown key"),
    (["--set", "resolution=-5"], "resolution: expected an integer >= 4, got -5"),
    (["--set", "resolution=0.5"], "resolution: expected an integer"),
    (["--set", "formulation=sph"], "formulation: expected one of colagrossi_landrini, monaghan"),
    (["--set", "density_ratio=abc"], "density_ratio: expected a number"),
    (["--set", "walls=sticky"], "walls: expected one of free_slip, no_slip"),
    (["--set", "novalue"], "--set: expected key=value"),
])
def test_bad_input_exits_2_with_one_clear_line(sph, tmp_path, args, message):
    out = tmp_path / "bad"
    proc = sph("run", "--scene", "hydrostatic", *args, "--out", out, check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr
    assert not (out / "summary.json").exists()


def test_unknown_scene_and_bad_toml_exit_2(sph, tmp_path):
    proc = sph("run", "--scene", "nope", check=False)
    assert proc.returncode == 2 and "unknown scene 'nope'" in proc.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("scene = 'hydrostatic'\nresolution = = 3\n")
    proc = sph("run", bad, check=False)
    assert proc.returncode == 2 and "TOML syntax error" in proc.stderr
    typed = tmp_path / "typed.toml"
    typed.write_text("scene = 'hydrostatic'\n[output]\nframe_interval = 'often'\n")
    proc = sph("run", typed, check=False)
    assert proc.returncode == 2 and "output.frame_interval: expected a number" in proc.stderr


def test_unstable_is_a_verdict_not_an_error(sph, tmp_path):
    out = tmp_path / "u"
    args = ["run", "--scene", "hydrostatic", "--set", "resolution=10", "--set", "t_end=1",
            "--set", "monitor.max_density_deviation=1e-9", "--out", out, "--quiet"]
    proc = sph(*args, check=False)
    assert proc.returncode == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "unstable"
    assert "density deviation" in summary["reason"]
    assert summary["t_end_reached"] < 1.0
    assert sph(*args, "--fail-on-unstable", check=False).returncode == 1


def test_dry_run_prints_the_resolved_scene(sph):
    out = sph("run", "--scene", "hydrostatic", "--set", "formulation=monaghan", "--dry-run").stdout
    assert "formulation = 'monaghan'" in out and "[output]" in out


def test_last_row_is_written_when_a_frame_falls_on_the_end_time(sph, tmp_path):
    # A frame written at t_end used to count as the last diagnostics row (0.02 x 50
    # accumulates past 1.0, so no row was due there): the final row went missing.
    out = tmp_path / "rt"
    sph("run", "--scene", "rayleigh_taylor", "--set", "resolution=10", "--set", "t_end=1",
        "--set", "output.diagnostics_interval=0.02", "--set", "output.frame_interval=1",
        "--out", out, "--quiet", "--threads", "1")
    data = np.genfromtxt(out / "diagnostics.csv", delimiter=",", names=True)
    assert data["t_star"][-1] == pytest.approx(1.0)
    assert (out / "frames" / "frames.pvd").read_text().count("<DataSet") == 2  # t = 0 and 1, once each
