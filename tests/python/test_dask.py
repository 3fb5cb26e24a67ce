"""Studies on a Dask cluster: a real scheduler and two workers on 127.0.0.1.

A sweep of six hydrostatic cases (2-4 s each on one thread) runs on the
cluster; one worker is killed with SIGKILL while it runs a case. The study
must still complete, with results identical to the local runner's (summary
figures and diagnostics.csv bytes): the scheduler gives the lost task to the
other worker, which takes the case's lock and runs it again (from its
checkpoint when this sph checkpoints).

Marked `dask` (about a minute): deselect with `-m "not dask"`. Every process
started here is killed at the end, and each also stops by itself
(scheduler idle timeout, worker lifetime and death timeout).
"""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from studies.runner import CHECKPOINT, sph_executable, sph_features

pytest.importorskip("distributed", reason="python3-distributed (Dask) is not installed")
pytestmark = pytest.mark.dask

ROOT = Path(__file__).resolve().parents[2]

SPEC = """
description = "six cases of a few seconds for the Dask test"
scene = "hydrostatic"
formulations = ["colagrossi_landrini", "monaghan"]
[set]
resolution = 28
t_end = 8.0
output.frame_interval = 0
[axes]
density_ratio = [0.5, 0.25, 0.1]
"""


def dask_command(role: str) -> list[str]:
    """`dask scheduler` / `dask worker` (Debian 12's python3-distributed), or the older names."""
    if shutil.which("dask"):
        return [shutil.which("dask"), role]
    if shutil.which(f"dask-{role}"):
        return [shutil.which(f"dask-{role}")]
    return [sys.executable, "-m", f"distributed.cli.dask_{role}"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(condition, seconds: float, what: str, poll: float = 0.05):
    deadline = time.monotonic() + seconds
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {seconds} s waiting for {what}")
        time.sleep(poll)


@dataclass
class Cluster:
    address: str
    scheduler_file: Path
    workers: list
    logs: Path


@pytest.fixture(scope="module")
def cluster(sph, tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("cluster")
    procs: list[subprocess.Popen] = []
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # workers import studies.runner

    def start(args: list[str], name: str) -> subprocess.Popen:
        with open(tmp_path / f"{name}.log", "w") as log:
            proc = subprocess.Popen(args, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT,
                                    start_new_session=True)  # its own group: killed with its sph
        procs.append(proc)
        return proc

    try:
        port = free_port()
        scheduler_file = tmp_path / "scheduler.json"
        start([*dask_command("scheduler"), "--host", "127.0.0.1", "--port", str(port),
               "--scheduler-file", str(scheduler_file), "--no-dashboard", "--idle-timeout", "300"],
              "scheduler")
        address = f"tcp://127.0.0.1:{port}"

        def listening():
            with socket.socket() as s:
                return s.connect_ex(("127.0.0.1", port)) == 0

        wait_for(listening, 30, "the scheduler to listen")
        workers = [start([*dask_command("worker"), address, "--nthreads", "1", "--no-nanny",
                          "--no-dashboard", "--name", f"worker{k}", "--host", "127.0.0.1",
                          "--local-directory", str(tmp_path / f"worker{k}"),
                          "--death-timeout", "60", "--lifetime", "600s"], f"worker{k}")
                   for k in range(2)]
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        yield Cluster(address, scheduler_file, workers, tmp_path)
    finally:
        for proc in procs:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait(timeout=30)


def children(pid: int) -> list[int]:
    """Every process below `pid` (from /proc: a worker's sph runs under it)."""
    parent = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
                parent[int(entry.name)] = int(fields[1])
            except (OSError, IndexError, ValueError):
                continue
    found, frontier = [], [pid]
    while frontier:
        p = frontier.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        found += kids
        frontier += kids
    return found


def running_case(worker_pid: int) -> Path | None:
    """The case folder of the sph that this worker runs, if any (its `--out`/`--resume` folder)."""
    for pid in children(worker_pid):
        try:
            argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        words = [a.decode() for a in argv if a]
        if words and words[0].endswith("sph") and "run" in words:
            flag = "--resume" if "--resume" in words else "--out"
            if flag in words:
                return Path(words[words.index(flag) + 1])
    return None


def studies_command(spec: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "studies", "hydrostatic", "--spec", str(spec), "--out", str(out),
            "--checkpoint-interval", "1", *extra]


def case_folders(out: Path) -> dict[str, Path]:
    spec_folder = next(p for p in out.iterdir() if p.is_dir())
    return {p.name: p for p in (spec_folder / "runs").iterdir() if p.is_dir()}


def assert_same_results(local: Path, cluster: Path, cases: int) -> None:
    mine, theirs = case_folders(local), case_folders(cluster)
    assert len(mine) == cases and set(mine) == set(theirs)  # the same cases, the same keys
    for key, folder in mine.items():
        a = json.loads((folder / "summary.json").read_text())
        b = json.loads((theirs[key] / "summary.json").read_text())
        assert a["status"] == b["status"] == "completed"
        for field in ("steps", "t_end_reached", "particles", "metrics"):
            assert a[field] == b[field], (key, field)
        assert (folder / "diagnostics.csv").read_bytes() == \
            (theirs[key] / "diagnostics.csv").read_bytes(), key


def test_a_scheduler_file_reaches_the_cluster(cluster, tmp_path):
    # As under Slurm (studies/slurm/dask_study.sbatch): the address from the file.
    spec = tmp_path / "tiny.toml"
    spec.write_text(SPEC.replace("resolution = 28", "resolution = 8").replace("8.0", "0.2"))
    proc = subprocess.run(studies_command(spec, tmp_path / "out", "--scheduler",
                                          str(cluster.scheduler_file)),
                          cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "6 cases: 0 already done, 6 to run on the Dask cluster at" in proc.stderr
    assert "2 workers" in proc.stderr
    assert len(case_folders(tmp_path / "out")) == 6


def test_a_study_on_dask_survives_a_killed_worker(cluster, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    spec = tmp_path / "dask.toml"
    spec.write_text(SPEC)
    local = subprocess.run(studies_command(spec, tmp_path / "local", "--jobs", "2", "--quiet"),
                           cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert local.returncode == 0, local.stderr

    study = subprocess.Popen(studies_command(spec, tmp_path / "cluster", "--scheduler", cluster.address),
                             cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, start_new_session=True)
    try:
        victim = cluster.workers[0]
        checkpoints = sph_features(sph_executable()).resume

        def mid_case():
            assert study.poll() is None, "the study ended before a worker could be killed"
            folder = running_case(victim.pid)
            if folder is None or (folder / "summary.json").exists():
                return None
            if checkpoints and not (folder / CHECKPOINT).exists():
                return None  # kill once there is a checkpoint to resume from
            started = (folder / "run.log").stat().st_mtime
            return folder if time.time() - started > 1.0 else None

        folder = wait_for(mid_case, 60, "worker0 to be a second into a case")
        os.killpg(victim.pid, signal.SIGKILL)  # the worker and its sph, as a node failure would
        victim.wait(timeout=30)
        assert not (folder / "summary.json").exists(), "the case finished before the kill"
        out, err = study.communicate(timeout=120)
    finally:
        if study.poll() is None:
            os.killpg(study.pid, signal.SIGKILL)
            study.wait(timeout=30)
    assert study.returncode == 0, err
    assert "6 cases: 0 already done, 6 to run on the Dask cluster" in err
    assert json.loads((folder / "summary.json").read_text())["status"] == "completed"
    assert_same_results(tmp_path / "local", tmp_path / "cluster", cases=6)
    if checkpoints:
        assert "(resumed)" in err, err
    manifest = json.loads((tmp_path / "cluster" / "dask" / "study.json").read_text())
    assert manifest["status"] == "done" and manifest["cases"] == 6


def test_a_local_dask_cluster_gives_the_local_runners_results(sph, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    spec = tmp_path / "dask.toml"
    spec.write_text(SPEC.replace("resolution = 28", "resolution = 10").replace("8.0", "1.0"))
    for out, extra in (("local", []), ("cluster", ["--scheduler", "local"])):
        proc = subprocess.run(studies_command(spec, tmp_path / out, "--jobs", "2", *extra), cwd=ROOT,
                              env=env, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
    assert "to run on a local Dask cluster, 2 workers" in proc.stderr
    assert_same_results(tmp_path / "local", tmp_path / "cluster", cases=6)
