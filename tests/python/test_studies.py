"""The studies package: the order fit, resuming a killed study, a small study end to end.

Real runs use the hydrostatic scene at tiny resolutions and short end times,
so the whole file takes seconds.
"""

import csv
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from studies.fit import fit_power_law, local_orders
from studies.runner import Case, run_cases
from studies.scenes import formulation_names
from studies.specs import SpecError, evaluate, load_spec

ROOT = Path(__file__).resolve().parents[2]


def read_csv(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


def write_spec(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


# --- the order fit ---------------------------------------------------------------------------

DX = np.array([0.1, 0.07, 0.05, 0.035, 0.025])


def test_fit_recovers_an_exact_power_law():
    fit = fit_power_law(DX, 3.0 * DX**2)
    assert fit.order == pytest.approx(2.0, abs=1e-12)
    assert fit.stderr < 1e-10
    assert fit.constant == pytest.approx(3.0)
    assert fit.points == 5
    assert local_orders(DX, 3.0 * DX**2)[1:] == pytest.approx([2.0] * 4)


def test_fit_standard_error_matches_regression_theory():
    rng = np.random.default_rng(7)
    error = 0.5 * DX**1.5 * np.exp(rng.normal(0.0, 0.05, DX.size))
    fit = fit_power_law(DX, error)
    reference = stats.linregress(np.log(DX), np.log(error))
    assert fit.order == pytest.approx(reference.slope)
    assert fit.stderr == pytest.approx(reference.stderr)
    # Calibrated: with n - 2 = 3 degrees of freedom, |p - 1.5| < stderr in 60.9 % of trials.
    inside = 0
    trials = 2000
    for _ in range(trials):
        noisy = 0.5 * DX**1.5 * np.exp(rng.normal(0.0, 0.05, DX.size))
        f = fit_power_law(DX, noisy)
        inside += abs(f.order - 1.5) < f.stderr
    assert inside / trials == pytest.approx(2 * stats.t.cdf(1.0, 3) - 1, abs=0.035)


def test_fit_drops_unusable_points_and_says_how_many_it_used():
    fit = fit_power_law(DX, [1e-2, np.nan, 0.0, 2.5e-3, 1.25e-3])
    assert fit.points == 3
    two = fit_power_law([0.1, 0.05], [4e-2, 1e-2])
    assert two.order == pytest.approx(2.0) and np.isnan(two.stderr) and two.points == 2
    none = fit_power_law([0.1], [1e-2])
    assert np.isnan(none.order) and none.points == 1
    assert "no fit" in none.describe()


def test_scale_expressions_are_arithmetic_on_the_scene_only():
    names = {"g": 1.0, "depth_heavy": 0.5, "depth_light": 0.5, "sound_speed_heavy": 10.0}
    assert evaluate("sqrt(g * (depth_heavy + depth_light))", names) == pytest.approx(1.0)
    assert evaluate("sound_speed_heavy**2 / 7", names) == pytest.approx(100 / 7)
    assert evaluate(2.5, names) == 2.5
    with pytest.raises(SpecError, match="'radius' is not a number"):
        evaluate("sqrt(g * radius)", names)
    with pytest.raises(SpecError, match="only numbers"):
        evaluate("__import__('os')", names)


def test_specs_are_checked(tmp_path):
    for name in ("hydrostatic", "interfacial_wave"):
        assert load_spec("convergence", name).scene == name
    for name in ("hydrostatic", "rising_bubble", "interfacial_wave"):
        assert load_spec("stability", name).sweeps
    with pytest.raises(SpecError, match="at least 4 levels"):
        load_spec("convergence", {"scene": "hydrostatic", "metric": "m", "resolution_key": "r",
                                  "ladder": [1, 2, 3]})
    with pytest.raises(SpecError, match="unknown key ladders"):
        load_spec("convergence", {"scene": "hydrostatic", "metric": "m", "resolution_key": "r",
                                  "ladder": [1, 2, 3, 4], "ladders": []})
    with pytest.raises(SpecError, match="no convergence spec named 'nope'"):
        load_spec("convergence", "nope")


# --- the runner and resuming -----------------------------------------------------------------

def test_runner_reruns_a_case_whose_summary_is_missing_or_broken(sph, tmp_path):
    cases = [Case("hydrostatic", {"resolution": n, "t_end": 0.1, "output.frame_interval": 0})
             for n in (8, 10, 12)]
    first = run_cases(cases, tmp_path, jobs=2, progress=False)
    assert [r.cached for r in first] == [False] * 3
    (first[0].directory / "summary.json").unlink()  # a run killed before it finished
    (first[1].directory / "summary.json").write_text('{"status": "compl')  # cut short
    second = run_cases(cases, tmp_path, jobs=2, progress=False)
    assert [r.cached for r in second] == [False, False, True]
    assert all(r.status == "completed" for r in second)


def test_cases_that_resolve_alike_run_once(sph, tmp_path):
    # The same scene reached two ways (a default spelt out) is one case, run once.
    cases = [Case("hydrostatic", {"resolution": 8, "t_end": 0.1}, label={"sweep": "a"}),
             Case("hydrostatic", {"resolution": 8, "t_end": 0.1, "cfl": 0.25}, label={"sweep": "b"})]
    first, second = run_cases(cases, tmp_path, jobs=2, progress=False)
    assert first.directory == second.directory and first.summary == second.summary
    assert len(list((tmp_path / "runs").iterdir())) == 1


def test_rejected_input_is_a_row_in_a_sweep_and_an_error_otherwise(sph, tmp_path):
    cases = [Case("hydrostatic", {"resolution": 8, "t_end": 0.1, "cfl": cfl}) for cfl in (0.25, 3.0)]
    with pytest.raises(ValueError, match="cfl: expected a number > 0 and <= 2"):
        run_cases(cases, tmp_path, progress=False)
    results = run_cases(cases, tmp_path, progress=False, record_bad_input=True)
    assert [r.status for r in results] == ["completed", "rejected"]
    assert "cfl" in results[1].summary["reason"]


RESUME_SPEC = """
scene = "hydrostatic"
metric = "pressure_error_l2"
resolution_key = "resolution"
ladder = [8, 10, 12, 24]
[axes]
formulation = ["monaghan", "colagrossi_landrini"]
[set]
t_end = 2.0
"""


def test_a_killed_study_resumes_without_rerunning_finished_cases(sph, tmp_path):
    # A real process, killed with its running `sph` by SIGKILL as in a crash.
    spec = write_spec(tmp_path / "resume.toml", RESUME_SPEC)
    out = tmp_path / "out"
    runs = out / "resume" / "runs"
    command = [sys.executable, "-m", "studies", "convergence", "--spec", str(spec),
               "--out", str(out), "--jobs", "1"]
    proc = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 60
    while not list(runs.glob("*/summary.json")):
        assert proc.poll() is None, "the study ended before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the study and its running sph, as a crash would
    proc.wait()
    finished = {p.parent: p.stat().st_mtime_ns for p in runs.glob("*/summary.json")}
    started = [p for p in runs.iterdir() if p.is_dir()]
    assert 1 <= len(finished) < 8, "the kill came too late to test resuming"
    assert not (out / "resume" / "convergence.csv").exists()

    again = subprocess.run([*command[:-1], "2"], cwd=ROOT, capture_output=True, text=True,
                           timeout=120, check=True)
    assert f"8 cases: {len(finished)} already done, {8 - len(finished)} to run" in again.stderr
    for folder, mtime in finished.items():
        assert (folder / "summary.json").stat().st_mtime_ns == mtime, f"{folder} was rerun"
    for folder in started:  # a killed run's folder, if any, now holds a finished run
        assert json.loads((folder / "summary.json").read_text())["status"] == "completed"
    rows = read_csv(out / "resume" / "convergence_runs.csv")
    assert len(rows) == 8 and {r["status"] for r in rows} == {"completed"}
    fits = read_csv(out / "resume" / "convergence.csv")
    assert [r["formulation"] for r in fits] == ["monaghan", "colagrossi_landrini"]
    assert all(r["points"] == "4" and r["excluded"] == "none" for r in fits)


# --- a small real study, end to end ----------------------------------------------------------

SMALL_SPEC = """
description = "tiny hydrostatic ladder for CI"
scene = "hydrostatic"
metric = "pressure_error_l2"
resolution_key = "resolution"
ladder = [8, 10, 12, 16]
[axes]
formulation = ["monaghan", "colagrossi_landrini"]
kernel = ["wendland_c2"]
[set]
t_end = 0.5
"""

SMALL_SWEEP = """
scene = "hydrostatic"
[set]
resolution = 8
t_end = 0.2
[scaled.sound_speed_factor]
key = "sound_speed_heavy"
scale = "sqrt(g * (depth_heavy + depth_light))"
[[sweeps]]
name = "cfl"
axes = { cfl = [0.25, 3.0] }
[[sweeps]]
name = "sound_speed"
axes = { sound_speed_factor = [5, 10], density_ratio = [0.5, 0.1] }
"""


def test_small_studies_end_to_end(sph, studies, tmp_path):
    results = tmp_path / "results"
    spec = write_spec(tmp_path / "small.toml", SMALL_SPEC)
    conv = studies("convergence", "--spec", spec, "--out", results / "convergence",
                   "--set", "artificial_viscosity_alpha=0.05")
    folder = results / "convergence" / "small"
    for name in ("convergence.csv", "convergence.json", "convergence.md", "convergence_runs.csv",
                 "convergence.png", "study.json"):
        assert (folder / name).exists(), name
    assert "8 cases: 0 already done, 8 to run" in conv.stderr
    assert "ETA" in conv.stderr
    fits = {r["formulation"]: r for r in read_csv(folder / "convergence.csv")}
    for fit in fits.values():
        assert fit["points"] == "4"
        assert np.isfinite(float(fit["order"])) and np.isfinite(float(fit["order_stderr"]))
    runs = read_csv(folder / "convergence_runs.csv")
    assert len(runs) == 8
    for row in runs:  # every point can be rerun by hand from its folder
        scene = (ROOT / row["run"] if not Path(row["run"]).is_absolute() else Path(row["run"]))
        text = (scene / "scene.toml").read_text()
        assert f"resolution = {row['resolution']}" in text and "artificial_viscosity_alpha = 0.05" in text
    manifest = json.loads((folder / "study.json").read_text())
    assert manifest["status"] == "done" and "--set artificial_viscosity_alpha=0.05" in manifest["command"]
    # The binary that ran is named by its digest (the revision names the studies' tree only).
    assert manifest["executable_sha256"] == hashlib.sha256(Path(os.environ["SPH_EXE"]).read_bytes()).hexdigest()

    wp = studies("work-precision", "--spec", spec, "--from", results / "convergence",
                 "--out", results / "work-precision", "--set", "artificial_viscosity_alpha=0.05")
    assert "8 cases: 8 already done, 0 to run" in wp.stderr  # the convergence runs, reused
    wp_folder = results / "work-precision" / "small"
    fastest = read_csv(wp_folder / "fastest.csv")
    assert fastest and all(r["fastest"] for r in fastest)
    assert {"best_monaghan", "best_colagrossi_landrini"} <= set(fastest[0])
    configs = read_csv(wp_folder / "work_precision.csv")
    assert all("acoustic" in r["dominant_limit"] for r in configs)
    assert all(float(r["cost_exponent"]) == pytest.approx(3.0, abs=0.3) for r in configs)
    assert (wp_folder / "work_precision.png").stat().st_size > 0

    sweep = write_spec(tmp_path / "sweep.toml", SMALL_SWEEP)
    stab = studies("stability", "--spec", sweep, "--out", results / "stability")
    stab_folder = results / "stability" / "sweep"
    cfl = read_csv(stab_folder / "stability_cfl.csv")
    # The sweep names no formulations: it runs every one `sph list --json` registers.
    registered = formulation_names()
    assert [(r["formulation"], r["cfl"], r["status"]) for r in cfl] == [
        (f, cfl, status) for f in registered for cfl, status in (("0.25", "completed"), ("3.0", "rejected"))]
    assert "expected a number > 0 and <= 2" in cfl[1]["reason"]
    speeds = read_csv(stab_folder / "stability_sound_speed.csv")
    assert len(speeds) == 4 * len(registered)
    assert {float(r["sound_speed_heavy"]) for r in speeds} == {5.0, 10.0}  # factor x sqrt(g H)
    for name in ("stability_cfl.png", "stability_sound_speed.png", "stability.md"):
        assert (stab_folder / name).exists()
    assert "rejected by sph" in stab.stderr

    missing = write_spec(tmp_path / "later.toml", SMALL_SPEC.replace('"hydrostatic"', '"no_such_scene"'))
    skipped = studies("convergence", "--spec", missing, "--out", results / "convergence")
    assert "skipped: scene 'no_such_scene' is not in `sph list --json`" in skipped.stderr

    report = tmp_path / "docs" / "verification" / "report.md"
    studies("report", "--results", results, "--out", report)
    text = report.read_text()
    for expected in ("## Convergence", "## Work–precision", "## Stability", "Skipped: scene 'no_such_scene'",
                     "-m studies convergence --spec", "figures/studies/convergence-small-convergence.png"):
        assert expected in text, expected
    figures = sorted(p.name for p in (report.parent / "figures" / "studies").iterdir())
    assert figures == ["convergence-small-convergence.png", "stability-sweep-stability_cfl.png",
                       "stability-sweep-stability_sound_speed.png",
                       "work-precision-small-work_precision.png"]


def test_every_command_has_help(studies):
    top = studies("--help")
    for command in ("convergence", "work-precision", "stability", "report"):
        assert command in top.stdout
        out = studies(command, "--help").stdout
        assert "--out" in out
    assert studies("nope", check=False).returncode == 2


def test_a_spec_naming_an_unknown_parameter_fails_before_running(sph, studies, tmp_path):
    spec = write_spec(tmp_path / "typo.toml", SMALL_SPEC.replace("t_end = 0.5", "t_ends = 0.5"))
    proc = studies("convergence", "--spec", spec, "--out", tmp_path / "o", check=False)
    assert proc.returncode != 0
    assert "t_ends is not a parameter of scene 'hydrostatic'" in proc.stderr
    assert not (tmp_path / "o" / "typo" / "runs").exists()
