"""Checkpoint and restart: a run killed (SIGKILL) or stopped (SIGTERM) at any
point and continued with `sph run --resume DIR` writes a diagnostics.csv,
frames and metrics bitwise identical to a run that was never interrupted, with
any thread count; a checkpoint of another scene, or a damaged one, is refused."""

import json
import random
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import sph_path

# Small cases of every scene, each with its own terms switched on (short: the file
# must stay well under two minutes on a loaded machine).
SCENES = {
    "hydrostatic": ["resolution=8", "t_end=0.5", "integrator=rk4", "walls=no_slip"],
    "interfacial_wave": ["resolution=18", "t_end=0.12", "integrator=predictor_corrector",
                         "surface_tension=0.01"],
    "rising_bubble": ["resolution=4", "t_end=0.3", "reynolds=100", "density_ratio=0.1"],
    "rayleigh_taylor": ["resolution=14", "t_end=0.15", "side_walls=periodic"],
    "static_drop": ["resolution=5", "t_end=0.15", "surface_tension=1", "surface_tension_model=cohesion",
                    "walls=free_slip"],
    "square_drop": ["resolution=4", "t_end=0.15", "surface_tension=1", "formulation=monaghan"],
    "hysing_bubble": ["resolution=4", "t_end=0.15"],
    "dam_break": ["resolution=8", "t_end=0.3", "wall_model=dummy"],  # dummy walls and air
    "poiseuille": ["resolution=14", "t_end=0.03", "density_ratio=0.5"],  # no-slip dummy walls, periodic x
}
# Every formulation, with the per-particle state it adds (number densities, summed
# densities and their masses, the light phase's shift), and the density diffusion term.
FORMULATIONS = {
    f"rising_bubble_{name}": ("rising_bubble", ["resolution=4", "t_end=0.15", "density_ratio=0.1",
                                                f"formulation={name}"])
    for name in ["hu_adams", "grenier", "rezavand_riemann"]
}
FORMULATIONS["hydrostatic_dummy_walls"] = ("hydrostatic", ["resolution=8", "t_end=0.5",
                                                           "wall_model=dummy"])
FORMULATIONS["hydrostatic_density_diffusion"] = ("hydrostatic", ["resolution=8", "t_end=0.5",
                                                                 "density_diffusion=0.1"])
CASES = {**{scene: (scene, sets) for scene, sets in SCENES.items()}, **FORMULATIONS}
# Counters and figures that a resumed run must reproduce exactly.
SAME = ["status", "t_end_reached", "time", "steps", "particles", "evaluations", "pair_interactions",
        "peak_particles_with_ghosts", "neighbour_rebuilds", "wall_reflections", "time_step_limits",
        "metrics", "wall_particles", "wall_crossings", "deepest_wall_crossing_dx"]


def run_args(scene, sets, out):
    args = [sph_path(), "run", "--scene", scene, "--out", str(out), "--quiet"]
    for s in sets:
        args += ["--set", s]
    return args


def outputs(folder: Path) -> dict:
    """Every result file that must be identical, by relative path."""
    files = [folder / "diagnostics.csv"] + sorted((folder / "frames").glob("*"))
    return {str(f.relative_to(folder)): f.read_bytes() for f in files if f.exists()}


def summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def reference_run(scene, sets, out) -> tuple[float, float]:
    """Runs to the end; returns the wall seconds to its first row and of its time loop."""
    start = time.monotonic()
    proc = subprocess.Popen(run_args(scene, sets, out) + ["--threads", "1"], stderr=subprocess.PIPE, text=True)
    while not (out / "diagnostics.csv").exists() and proc.poll() is None:
        time.sleep(0.005)
    first_row = time.monotonic()
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    assert summary(out)["status"] == "completed"
    assert not (out / "checkpoint.bin").exists()  # a finished run leaves none
    return first_row - start, time.monotonic() - first_row


def assert_same_run(resumed: Path, reference: Path):
    a, b = outputs(resumed), outputs(reference)
    assert sorted(a) == sorted(b)
    for name in a:
        assert a[name] == b[name], f"{name} differs"
    sa, sb = summary(resumed), summary(reference)
    for key in SAME:
        assert sa.get(key) == sb.get(key), key  # the wall keys only with dummy walls


def test_every_scene_is_covered():
    listed = json.loads(subprocess.run([sph_path(), "list", "--json"], capture_output=True, text=True,
                                       check=True).stdout)
    assert sorted(s["name"] for s in listed["scenes"]) == sorted(SCENES)


def test_every_formulation_is_covered():
    def listing(*args):
        return json.loads(subprocess.run([sph_path(), "list", *args, "--json"], capture_output=True,
                                         text=True, check=True).stdout)

    covered = set()
    for scene, sets in CASES.values():
        named = [s.split("=", 1)[1] for s in sets if s.startswith("formulation=")]
        if not named:  # the scene's default
            named = [p["default"] for p in listing(scene)["parameters"] if p["key"] == "formulation"]
        covered.update(named)
    assert sorted(f["name"] for f in listing()["formulations"]) == sorted(covered)


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_stopped_run_resumes_bitwise(tmp_path, case):
    # SIGTERM at a random moment (a fixed seed per case), then --resume with
    # another thread count: every probe's accumulated state (maxima, means,
    # time series) must come back, or the metrics differ.
    scene, sets = CASES[case]
    reference = tmp_path / "reference"
    _, wall = reference_run(scene, sets, reference)
    rng = random.Random(case)
    out = tmp_path / "stopped"
    for attempt in range(4):
        shutil.rmtree(out, ignore_errors=True)
        proc = subprocess.Popen(run_args(scene, sets, out) + ["--threads", "1"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        while not (out / "diagnostics.csv").exists() and proc.poll() is None:
            time.sleep(0.005)
        time.sleep(rng.uniform(0.1, 0.7) * wall / 2 ** attempt)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=600)
        if proc.returncode == 143:
            break
        assert proc.returncode == 0, err  # finished before the signal: try earlier
    else:
        pytest.fail("the run always finished before SIGTERM")
    stopped = summary(out)
    assert stopped["status"] == "interrupted" and 0 <= stopped["t_end_reached"] < summary(reference)["t_end_reached"]
    proc = subprocess.run([sph_path(), "run", "--resume", str(out), "--threads", "2", "--quiet"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert_same_run(out, reference)
    assert not (out / "checkpoint.bin").exists()


def checkpoint_id(folder: Path):
    try:
        st = (folder / "checkpoint.bin").stat()
    except FileNotFoundError:
        return None
    return st.st_ino, st.st_mtime_ns  # a new checkpoint is a new file (written, then renamed)


def test_a_run_killed_at_random_points_resumes_bitwise(tmp_path):
    # SIGKILL gives no warning: the continuation starts from the last periodic
    # checkpoint, and the frames and rows written after it are written again.
    # The kills land after a random number of checkpoints plus a random part of
    # the interval, so anywhere between two checkpoints, whatever the machine's load.
    scene = "rising_bubble"
    sets = ["resolution=8", "t_end=2", "density_ratio=0.1", "output.frame_interval=0.05",
            "output.diagnostics_interval=0.01"]
    reference = tmp_path / "reference"
    reference_run(scene, sets, reference)
    rng = random.Random(20240611)
    out = tmp_path / "killed"
    interval = 0.02
    kills = 0
    while True:
        resume = checkpoint_id(out) is not None
        argv = [sph_path(), "run", "--resume", str(out), "--quiet"] if resume else run_args(scene, sets, out)
        proc = subprocess.Popen(argv + ["--threads", rng.choice(["1", "2"]), "--checkpoint-interval", str(interval)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if kills < 3:
            wanted, seen, last = rng.randint(2, 6), 0, checkpoint_id(out)
            while proc.poll() is None and seen < wanted:
                now = checkpoint_id(out)
                if now != last:
                    seen, last = seen + 1, now
                time.sleep(0.002)
            time.sleep(rng.uniform(0.0, interval))
            if proc.poll() is None:
                proc.kill()
                proc.wait()
                kills += 1
                continue
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err
        break
    assert kills == 3
    assert_same_run(out, reference)


def interrupted_run(tmp_path) -> Path:
    out = tmp_path / "run"
    proc = subprocess.Popen(run_args("hydrostatic", ["resolution=20", "t_end=40"], out) + ["--threads", "1"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while not (out / "diagnostics.csv").exists():
        assert proc.poll() is None
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=600) == 130
    assert summary(out)["status"] == "interrupted"
    return out


def test_a_checkpoint_of_another_scene_or_a_damaged_one_is_refused(sph, tmp_path):
    out = interrupted_run(tmp_path)
    checkpoint = (out / "checkpoint.bin").read_bytes()
    toml = (out / "scene.toml").read_text()

    def refused(*needles):
        proc = sph("run", "--resume", out, "--quiet", check=False)
        assert proc.returncode == 2, proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and all(n in lines[0] for n in needles), proc.stderr
        assert (out / "summary.json").exists()  # a refusal touches nothing

    (out / "scene.toml").write_text(toml.replace("resolution = 20", "resolution = 22"))
    refused("another scene")
    (out / "scene.toml").write_text(toml)
    damaged = bytearray(checkpoint)
    damaged[len(damaged) // 2] ^= 0x40
    (out / "checkpoint.bin").write_bytes(bytes(damaged))
    refused("damaged")
    (out / "checkpoint.bin").write_bytes(checkpoint[: len(checkpoint) // 3])
    refused("checkpoint:")
    (out / "checkpoint.bin").write_bytes(b"not a checkpoint")
    refused("not a checkpoint")
    (out / "checkpoint.bin").unlink()
    refused("--resume: no checkpoint")
    # And a resume takes its scene from DIR alone.
    (out / "checkpoint.bin").write_bytes(checkpoint)
    proc = sph("run", "--resume", out, "--set", "resolution=4", check=False)
    assert proc.returncode == 2 and "--resume" in proc.stderr
    proc = sph("run", "--resume", tmp_path / "nothing", check=False)
    assert proc.returncode == 2 and "no scene.toml" in proc.stderr


@pytest.mark.parametrize("value", ["0", "-1", "nan", "soon"])
def test_the_checkpoint_interval_is_a_positive_number_of_seconds(sph, tmp_path, value):
    proc = sph("run", "--scene", "hydrostatic", "--checkpoint-interval", value, "--out", tmp_path / "x",
               check=False)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "--checkpoint-interval" in proc.stderr
    assert not (tmp_path / "x").exists()
