"""Short runs of the AddressSanitizer + UBSan build (the `asan` preset, which
holds the Wendland kernel's pair loops only): every scene, every formulation,
every integrator and optional term, a checkpoint and a resume, and the fault
paths. The sanitizers end the process with exit code 86 (ASan) or 87 (UBSan)
on the first error (CMakePresets.json), which fails the run it is in.

Run by `ctest --preset asan`, with SPH_EXE the sanitized binary."""

import json
import signal
import subprocess
import time

import pytest

from conftest import sph_path

RUNS = {
    "hydrostatic_verlet_xsph_reinit": ["--scene", "hydrostatic", "--set", "resolution=8", "--set", "t_end=0.3",
                                       "--set", "xsph_epsilon=0.5", "--set", "density_reinit_interval=5",
                                       "--set", "output.frame_interval=0.15"],
    "hydrostatic_monaghan_rk4_noslip": ["--scene", "hydrostatic", "--set", "resolution=8", "--set", "t_end=0.2",
                                        "--set", "formulation=monaghan", "--set", "integrator=rk4",
                                        "--set", "walls=no_slip", "--set", "density_reinit_interval=3",
                                        "--set", "density_reinit_method=shepard"],
    "interfacial_wave_pc_csf": ["--scene", "interfacial_wave", "--set", "resolution=18", "--set", "t_end=0.05",
                                "--set", "integrator=predictor_corrector", "--set", "surface_tension=0.01"],
    "rising_bubble_viscous": ["--scene", "rising_bubble", "--set", "resolution=4", "--set", "t_end=0.2",
                              "--set", "reynolds=100"],
    "rayleigh_taylor_periodic": ["--scene", "rayleigh_taylor", "--set", "resolution=14", "--set", "t_end=0.2",
                                 "--set", "side_walls=periodic"],
    "static_drop_cohesion_walls": ["--scene", "static_drop", "--set", "resolution=5", "--set", "t_end=0.1",
                                   "--set", "surface_tension=1", "--set", "surface_tension_model=cohesion",
                                   "--set", "walls=free_slip"],
    "square_drop_monaghan_csf": ["--scene", "square_drop", "--set", "resolution=4", "--set", "t_end=0.1",
                                 "--set", "surface_tension=1", "--set", "formulation=monaghan"],
    "hysing_bubble": ["--scene", "hysing_bubble", "--set", "resolution=4", "--set", "t_end=0.1"],
    "hydrostatic_density_diffusion": ["--scene", "hydrostatic", "--set", "resolution=8", "--set", "t_end=0.2",
                                      "--set", "density_diffusion=0.1"],
    # The one-byte neighbour list: periodic shifts, and keep_if through the two-phase dummy walls.
    "rayleigh_taylor_periodic_compact_list": ["--scene", "rayleigh_taylor", "--set", "resolution=14",
                                              "--set", "t_end=0.1", "--set", "side_walls=periodic",
                                              "--set", "neighbour_list=compact"],
    "dam_break_air_dummy_compact_list": ["--scene", "dam_break", "--set", "resolution=8", "--set", "t_end=0.1",
                                         "--set", "wall_model=dummy",
                                         "--set", "neighbour_list=compact"],
    # The two-step Verlet's carried state through reorders and re-initialisations (every 20 steps).
    "dam_break_verlet_leapfrog_fourtakas": ["--scene", "dam_break", "--set", "resolution=8", "--set", "t_end=0.2",
                                            "--set", "light_phase=none", "--set", "integrator=verlet_leapfrog",
                                            "--set", "density_diffusion=0.1",
                                            "--set", "density_diffusion_model=fourtakas"],
    **{f"rising_bubble_{name}": ["--scene", "rising_bubble", "--set", "resolution=4", "--set", "t_end=0.1",
                                 "--set", "density_ratio=0.1", "--set", f"formulation={name}"]
       for name in ("hu_adams", "grenier", "rezavand_riemann")},
}


def sph(*args, timeout=600):
    return subprocess.run([sph_path(), *map(str, args)], capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("name", sorted(RUNS))
def test_a_short_run_is_clean_under_the_sanitizers(tmp_path, name):
    proc = sph("run", *RUNS[name], "--out", tmp_path, "--quiet", "--threads", "2")
    assert proc.returncode == 0, proc.stderr[-4000:]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "completed", summary["reason"]


def test_a_checkpoint_and_a_resume_are_clean(tmp_path):
    argv = [sph_path(), "run", "--scene", "rising_bubble", "--set", "resolution=4", "--set", "t_end=5",
            "--out", str(tmp_path), "--quiet", "--checkpoint-interval", "0.2"]
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, text=True)
    while not (tmp_path / "checkpoint.bin").exists():
        assert proc.poll() is None, proc.stderr.read()[-4000:]
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 143, err[-4000:]
    (tmp_path / "scene.toml").write_text((tmp_path / "scene.toml").read_text().replace("t_end = 5.0", "t_end = 0.3"))
    refused = sph("run", "--resume", tmp_path)
    assert refused.returncode == 2 and "another scene" in refused.stderr
    (tmp_path / "scene.toml").write_text((tmp_path / "scene.toml").read_text().replace("t_end = 0.3", "t_end = 5.0"))
    # Resume, and stop again at once: the restore path, then a second checkpoint.
    proc = subprocess.Popen([sph_path(), "run", "--resume", str(tmp_path), "--quiet"], stderr=subprocess.PIPE,
                            text=True)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode in (130, 0), err[-4000:]
    assert json.loads((tmp_path / "summary.json").read_text())["status"] in ("interrupted", "completed")


@pytest.mark.parametrize("args, code", [
    (["run", "--scene", "hydrostatic", "--set", "resolution=100000", "--dry-run"], 2),
    (["run", "--scene", "hydrostatic", "--set", "output.diagnostics_interval=1e-20", "--dry-run"], 2),
    (["run", "--scene", "hydrostatic", "--set", "kernel=cubic_spline", "--dry-run"], 2),
    (["run", "--scene", "hydrostatic", "--set", "width=0.025", "--dry-run"], 2),
    (["run", "--scene", "hydrostatic", "--set", "formulation=" + "x" * 100000, "--dry-run"], 2),
    (["run", "--scene", "hydrostatic", "--threads", "0"], 2),
    (["run", "--scene", "hydrostatic", "--out", "/proc/x"], 3),
    (["bench", "--repeats", "0"], 2),
    (["bench", "--particles", "100", "--steps", "2", "--repeats", "1", "--threads", "1"], 0),
])
def test_the_fault_paths_are_clean(args, code):
    proc = sph(*args)
    assert proc.returncode == code, proc.stderr[-4000:]
    if code:
        assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr[-4000:]


def test_a_kernel_not_built_is_an_input_error():
    proc = sph("run", "--scene", "hydrostatic", "--set", "kernel=cubic_spline", "--dry-run")
    listed = json.loads(sph("list", "--json").stdout)
    built = {k["name"]: k["built"] for k in listed["kernels"]}
    if built["cubic_spline"]:
        pytest.skip("this binary holds every kernel")
    assert proc.returncode == 2
    assert "kernel: 'cubic_spline' is not built into this binary" in proc.stderr
