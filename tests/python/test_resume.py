"""Checkpoint and restart in the runner.

When `sph run --help` lists --resume and --checkpoint-interval, the runner
passes the interval to every case and continues a case whose folder holds a
checkpoint but no finished summary (none, or `interrupted`) with
`sph run --resume <folder>`; otherwise it runs such a case again from the start.

The runner's decisions are tested with tests/python/fake_sph.py (real runs,
with the checkpoint behaviour scripted); the last two tests need an sph that
checkpoints, and are skipped, with the reason, until the solver offers it.
"""

import concurrent.futures as futures
import json
import signal
import subprocess
import time
from pathlib import Path

import pytest

from studies.runner import (CHECKPOINT, MAX_RESUMES, Case, case_key, resolve, run_cases,
                            sph_executable, sph_features)

CASE = Case("hydrostatic", {"resolution": 8, "t_end": 0.2, "output.frame_interval": 0})


def folder_of(case: Case, runs: Path) -> Path:
    return runs / case_key(resolve(case))


def resume_calls(runs: list[list[str]]) -> list[list[str]]:
    return [r for r in runs if "--resume" in r]


def test_an_interrupted_run_is_resumed_with_the_checkpoint_interval(fake_sph, tmp_path):
    fake_sph.set(checkpoints=1, fresh="interrupt")
    [result] = run_cases([CASE], tmp_path, progress=False, checkpoint_interval=7.0)
    assert result.status == "completed" and result.resumed and not result.cached
    fresh, resumed = fake_sph.runs()
    assert "--resume" not in fresh and fresh[fresh.index("--checkpoint-interval") + 1] == "7"
    assert resumed == ["run", "--resume", str(result.directory.resolve()), "--threads", "1",
                       "--quiet", "--checkpoint-interval", "7"]
    log = (result.directory / "run.log").read_text()
    assert log.count("$ ") == 2  # both attempts, in one log


def test_a_killed_run_is_resumed_by_the_next_study(fake_sph, tmp_path):
    fake_sph.set(checkpoints=1, fresh="die")
    [first] = run_cases([CASE], tmp_path, progress=False, checkpoint_interval=0)
    assert first.status == "crashed" and "code 137" in first.summary["reason"]
    assert (first.directory / CHECKPOINT).exists()
    assert all("--checkpoint-interval" not in r for r in fake_sph.runs())  # 0: none
    [again] = run_cases([CASE], tmp_path, progress=False, checkpoint_interval=0)
    assert again.status == "completed" and again.resumed
    assert len(resume_calls(fake_sph.runs())) == 1 and len(fake_sph.runs()) == 2


def test_a_refused_checkpoint_starts_the_case_over(fake_sph, tmp_path):
    fake_sph.set(checkpoints=1)
    directory = folder_of(CASE, tmp_path / "runs")
    directory.mkdir(parents=True)
    (directory / "scene.toml").write_text(resolve(CASE))
    (directory / CHECKPOINT).write_text("damaged")
    [result] = run_cases([CASE], tmp_path, progress=False)
    assert result.status == "completed" and not result.resumed
    assert [("--resume" in r) for r in fake_sph.runs()] == [True, False]
    assert (directory / f"{CHECKPOINT}.refused").read_text() == "damaged"


def test_a_case_interrupted_again_and_again_is_given_up(fake_sph, tmp_path):
    fake_sph.set(checkpoints=1, fresh="interrupt", resume="interrupt")
    [result] = run_cases([CASE], tmp_path, progress=False)
    assert result.status == "crashed" and f"interrupted {MAX_RESUMES + 1} times" in result.summary["reason"]
    assert len(resume_calls(fake_sph.runs())) == MAX_RESUMES


def test_without_resume_in_sph_a_stale_checkpoint_is_ignored(fake_sph, tmp_path):
    fake_sph.set(checkpoints=0)  # `run --help` lists neither option
    directory = folder_of(CASE, tmp_path / "runs")
    directory.mkdir(parents=True)
    (directory / "scene.toml").write_text(resolve(CASE))
    (directory / CHECKPOINT).write_text("state")
    (directory / "summary.json").write_text(json.dumps({"status": "interrupted"}))
    [result] = run_cases([CASE], tmp_path, progress=False)
    assert result.status == "completed" and not result.resumed
    [call] = fake_sph.runs()
    assert "--resume" not in call and "--checkpoint-interval" not in call


def test_two_runners_sharing_a_case_store_run_a_case_once(fake_sph, tmp_path):
    # Both find the case unfinished and submit it; the case's lock lets one run it while
    # the other waits, then finds its summary (a local and a cluster runner alike).
    fake_sph.set(checkpoints=0)
    case = Case("hydrostatic", {"resolution": 16, "t_end": 2.0, "output.frame_interval": 0})
    with futures.ThreadPoolExecutor(2) as pool:
        both = list(pool.map(lambda _: run_cases([case], tmp_path, progress=False)[0], range(2)))
    assert len(fake_sph.runs()) == 1
    assert sorted(r.cached for r in both) == [False, True]
    assert both[0].summary == both[1].summary


# --- with an sph that checkpoints -------------------------------------------------------------

def checkpointing_sph() -> str:
    exe = sph_executable()
    if not sph_features(exe).resume:
        pytest.skip("`sph run --help` lists no --resume: this sph cannot checkpoint yet")
    return exe


# About 4 s on one thread: long enough for checkpoints every second.
LONG = Case("hydrostatic", {"resolution": 28, "t_end": 8.0, "output.frame_interval": 0})


def start_and_stop(exe: str, directory, sig: int) -> None:
    """Runs LONG into its case folder and sends `sig` once it has written a checkpoint."""
    proc = subprocess.Popen([exe, "run", *LONG.arguments(), "--out", str(directory), "--threads", "1",
                             "--quiet", "--checkpoint-interval", "1"])
    try:
        deadline = time.monotonic() + 60
        while not (directory / CHECKPOINT).exists():
            assert proc.poll() is None, "the run ended before its first checkpoint"
            assert time.monotonic() < deadline
            time.sleep(0.05)
        proc.send_signal(sig)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def same_run(a, b) -> None:
    """Two runs of one case: identical diagnostics.csv bytes and summary figures."""
    assert (a / "diagnostics.csv").read_bytes() == (b / "diagnostics.csv").read_bytes()
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for key in ("status", "steps", "t_end_reached", "metrics"):
        assert sa[key] == sb[key], key


@pytest.mark.parametrize("sig, name", [(signal.SIGKILL, "killed"), (signal.SIGTERM, "terminated")])
def test_a_stopped_run_resumes_from_its_checkpoint_bitwise(sph, tmp_path, sig, name):
    exe = checkpointing_sph()
    reference = tmp_path / "reference"
    sph("run", *LONG.arguments(), "--out", reference, "--threads", "1", "--quiet")
    runs = tmp_path / "runs"
    directory = folder_of(LONG, runs)
    directory.mkdir(parents=True)
    start_and_stop(exe, directory, sig)
    summary = directory / "summary.json"
    if sig == signal.SIGTERM:  # sph ends an interrupted run with a checkpoint and says so
        assert json.loads(summary.read_text())["status"] == "interrupted"
    else:
        assert not summary.exists()
    [result] = run_cases([LONG], tmp_path, progress=False, runs_dir=runs, checkpoint_interval=1)
    assert result.resumed, (directory / "run.log").read_text()
    same_run(directory, reference)
