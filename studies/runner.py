"""Run many `sph run` cases, each at most once, on this machine or on a Dask cluster.

A case is identified by its *resolved* scene (the scene.toml that `sph run
--dry-run` prints, every default filled in), so a study that is stopped and
started again skips the cases whose results already exist, and a changed
default is a new case.

A case's folder is `runs/<key>/` (key = hash of the resolved scene) and holds
what `sph run` writes there (scene.toml, summary.json, diagnostics.csv,
checkpoint.bin) plus run.log. `sph` writes summary.json last and atomically,
so a folder without it (or with status `interrupted`) is unfinished: the case
continues from its checkpoint (`sph run --resume`) when the built `sph` can,
and runs again from the start otherwise.

A lock file per case keeps two runners that share a case store (two studies,
a local run and a cluster run) from running one case twice at once. The lock
is also held by the running `sph`, so a case whose runner died is not started
again while its `sph` still writes; `sph` itself is killed when the thread
that started it dies (Linux parent-death signal), so that is brief.

Where the cases run: a pool of local threads, each waiting on one `sph`
process (the default), or a Dask cluster (`scheduler`): every case is a task
that runs `sph run ... --threads 1` in a subprocess on a worker and writes
into the same case store, which must be on a filesystem that every worker
sees at the same path. A worker that dies mid-case loses nothing but that
case's progress since its last checkpoint: the scheduler gives the task to
another worker, which takes the lock and resumes.
"""

from __future__ import annotations

import concurrent.futures as futures
import fcntl
import functools
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from .errors import InputError

ROOT = Path(__file__).resolve().parent.parent

#: Statuses that `sph` writes for a run that ended; `interrupted` (stopped with a
#: checkpoint) is not among them. The runner adds `rejected` (bad input, exit
#: code 2, only when asked to record it) and `crashed` (no summary.json; never cached).
FINISHED_STATUSES = ("completed", "unstable", "error")
CHECKPOINT = "checkpoint.bin"
DEFAULT_CHECKPOINT_INTERVAL = 60.0  # seconds of wall time between checkpoints
MAX_RESUMES = 5  # a case interrupted more often than this in one task is given up (crashed)
TASK_RETRIES = 2  # Dask: reruns of a task that raised (e.g. a filesystem hiccup)


class RejectedCase(InputError, ValueError):
    """`sph` refused a case's input (exit code 2)."""


class Stopped(Exception):
    """The study is stopping: a running case was terminated (its checkpoint, if any, is kept)."""


def sph_executable() -> str:
    exe = os.environ.get("SPH_EXE")
    if exe:
        return exe
    built = ROOT / "build" / "release" / "solver" / "app" / "sph"
    if built.exists():
        return str(built)
    raise SystemExit("sph executable not found: build first (./scripts/test) or set SPH_EXE")


def available_cores() -> int:
    """The cores this process may use (respects taskset and container limits)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class Features:
    """What this `sph run` offers beyond a plain run (older builds have neither)."""

    resume: bool  # --resume DIR
    checkpoint_interval: bool  # --checkpoint-interval SECONDS


@functools.lru_cache(maxsize=None)
def sph_features(exe: str) -> Features:
    proc = subprocess.run([exe, "run", "--help"], capture_output=True, text=True, timeout=60)
    text = proc.stdout + proc.stderr

    def lists(option: str) -> bool:
        return re.search(rf"(^|[\s,]){re.escape(option)}\b", text, re.MULTILINE) is not None

    return Features(lists("--resume"), lists("--checkpoint-interval"))


@dataclass
class Case:
    scene: str
    sets: dict = field(default_factory=dict)  # key -> value (written as key=value)
    label: dict = field(default_factory=dict)  # columns for tables (defaults to sets)

    def arguments(self) -> list[str]:
        args = ["--scene", self.scene]
        for key, value in self.sets.items():
            args += ["--set", f"{key}={format_value(value)}"]
        return args


@dataclass
class Result:
    case: Case
    directory: Path
    summary: dict
    cached: bool
    resumed: bool = False  # continued from a checkpoint

    @property
    def metrics(self) -> dict:
        return self.summary.get("metrics", {}) or {}

    @property
    def status(self) -> str:
        return self.summary.get("status", "crashed")

    def diagnostics(self):
        """diagnostics.csv as a dict of numpy arrays."""
        import numpy as np

        path = self.directory / "diagnostics.csv"
        data = np.genfromtxt(path, delimiter=",", names=True)
        return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def format_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, float) and value == float("inf"):
        return "inf"
    return str(value)


def resolve(case: Case) -> str:
    """The resolved scene.toml of a case; raises RejectedCase for bad input."""
    proc = subprocess.run([sph_executable(), "run", *case.arguments(), "--dry-run"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise RejectedCase(proc.stderr.strip() or f"sph run --dry-run failed ({proc.returncode})")
    return proc.stdout


def case_key(resolved: str) -> str:
    return hashlib.sha1(resolved.encode()).hexdigest()[:16]


def finished_summary(directory: Path, resolved: str) -> dict | None:
    """The summary of a finished run of exactly this resolved scene, else None.

    A folder whose scene.toml differs, or whose summary.json is missing, not
    valid JSON (a killed run) or `interrupted`, does not count as finished.
    """
    summary, scene = directory / "summary.json", directory / "scene.toml"
    try:
        if scene.read_text() != resolved:
            return None
        data = json.loads(summary.read_text())
    except (OSError, ValueError):  # json.JSONDecodeError and UnicodeDecodeError are ValueErrors
        return None
    return data if isinstance(data, dict) and data.get("status") in FINISHED_STATUSES else None


# --- one case: what a local thread or a Dask worker runs ---------------------------------------

@dataclass(frozen=True, repr=False)
class Job:
    """Everything needed to run one case, on this machine or a worker (plain data: picklable)."""

    exe: str
    arguments: tuple  # --scene NAME --set k=v ...
    directory: str  # absolute: a worker's working folder is not ours
    resolved: str
    threads: int = 1
    checkpoint_interval: float = DEFAULT_CHECKPOINT_INTERVAL  # 0: no checkpoints
    resume: bool = False  # this sph offers --resume
    checkpoints: bool = False  # this sph offers --checkpoint-interval

    def __repr__(self) -> str:  # what Dask's log lines show of a task
        return f"Job({self.directory})"


@dataclass(frozen=True)
class Outcome:
    summary: dict
    cached: bool
    resumed: bool = False


def _rejected(message: str) -> dict:
    return {"status": "rejected", "reason": message, "t_end_reached": float("nan")}


def _parent_death_prefix() -> list[str]:
    """`setpriv --pdeathsig KILL --`: sph dies with the thread that waits for it (Linux)."""
    exe = shutil.which("setpriv")
    return [exe, "--pdeathsig", "KILL", "--"] if exe and sys.platform.startswith("linux") else []


def _scene_matches(directory: Path, resolved: str) -> bool:
    try:
        return (directory / "scene.toml").read_text() == resolved
    except OSError:
        return False


def _read_summary(directory: Path) -> dict | None:
    try:
        data = json.loads((directory / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def execute(job: Job, should_stop=lambda: False, poll: float = 0.2) -> Outcome:
    """Runs one case unless it is finished (then returns its summary): idempotent.

    Resumes from the folder's checkpoint when there is one and `sph` can, also
    after a run that ended `interrupted`. Raises Stopped when should_stop()
    turns true while `sph` runs (sph gets SIGTERM and may write a checkpoint).
    """
    if should_stop():
        raise Stopped
    directory = Path(job.directory)
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / ".lock", "w") as lock:
        # Waits while another runner, or the sph of a runner that died, holds the case.
        fcntl.flock(lock, fcntl.LOCK_EX)
        summary = finished_summary(directory, job.resolved)
        if summary is not None:
            return Outcome(summary, cached=True)
        resumed = False
        log = directory / "run.log"
        for _ in range(MAX_RESUMES + 1):
            checkpoint = directory / CHECKPOINT
            resume = job.resume and checkpoint.exists() and _scene_matches(directory, job.resolved)
            if resume:
                argv = [job.exe, "run", "--resume", str(directory)]
            else:
                argv = [job.exe, "run", *job.arguments, "--out", str(directory)]
            argv += ["--threads", str(job.threads), "--quiet"]
            if job.checkpoints and job.checkpoint_interval > 0:
                argv += ["--checkpoint-interval", f"{job.checkpoint_interval:g}"]  # 60, not 60.0
            code, output = _run_logged(argv, log, lock.fileno(), should_stop, poll, append=resume)
            if code == 2 and resume:
                # This build refuses the checkpoint (another version, damaged): start over,
                # keeping the refused file for inspection.
                os.replace(checkpoint, directory / f"{CHECKPOINT}.refused")
                continue
            if code == 2:
                return Outcome(_rejected(output.strip() or "sph exited with code 2"), cached=False)
            summary = _read_summary(directory)
            resumed = resumed or resume
            if summary is not None and summary.get("status") == "interrupted" and job.resume \
                    and (directory / CHECKPOINT).exists():
                continue  # stopped from outside (a signal to sph): go on from its checkpoint
            if summary is None:
                tail = output.strip().splitlines()[-1:] or [""]
                summary = {"status": "crashed", "reason": f"sph exited with code {code} and wrote "
                           f"no summary.json ({tail[0]})".replace(" ()", ""),
                           "t_end_reached": float("nan")}
            return Outcome(summary, cached=False, resumed=resumed)
        return Outcome({"status": "crashed", "reason": f"interrupted {MAX_RESUMES + 1} times in a "
                        f"row", "t_end_reached": float("nan")}, cached=False, resumed=resumed)


def _run_logged(argv: list[str], log: Path, lock_fd: int, should_stop, poll: float,
                append: bool) -> tuple[int, str]:
    """Runs sph with its output in run.log (appended to when resuming); returns (code, output)."""
    with open(log, "a" if append else "w") as out:
        start = out.tell()
        out.write(f"$ {' '.join(argv)}\n")
        out.flush()
        # pass_fds: the running sph holds the case's lock too (see the module docstring).
        proc = subprocess.Popen(_parent_death_prefix() + argv, stdout=out,
                                stderr=subprocess.STDOUT, pass_fds=(lock_fd,))
        try:
            while True:
                try:
                    code = proc.wait(timeout=poll)
                    break
                except subprocess.TimeoutExpired:
                    if should_stop():
                        raise Stopped from None
        except BaseException:
            _terminate(proc)
            raise
    with open(log) as f:
        f.seek(start)
        f.readline()  # the command line
        return code, f.read()


def _terminate(proc: subprocess.Popen) -> None:
    """SIGTERM (sph may write a checkpoint and an `interrupted` summary), then SIGKILL."""
    if proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


# --- executors ---------------------------------------------------------------------------------

class LocalExecutor:
    """Threads of this process, each waiting on one `sph`."""

    def __init__(self, jobs: int) -> None:
        self.jobs = jobs
        self._stop = threading.Event()
        self._pool = futures.ThreadPoolExecutor(max_workers=jobs)

    def describe(self) -> str:
        return f"{self.jobs} workers"

    def submit(self, job: Job):
        return self._pool.submit(execute, job, self._stop.is_set, 0.2)

    def as_completed(self, pending):
        return futures.as_completed(pending)

    def stop(self) -> None:
        """Ends every running case (their folders stay unfinished: the next run resumes them)."""
        self._stop.set()
        self._pool.shutdown(wait=True, cancel_futures=True)

    def close(self) -> None:
        self._pool.shutdown(wait=True)


def execute_on_worker(job: Job, stop_event: str) -> Outcome:
    """A Dask task: one case, stopped when the client sets the study's stop event."""
    from distributed import Event

    event = Event(stop_event)
    return execute(job, event.is_set, poll=2.0)


def check_worker(runs_dir: str, exe: str) -> str:
    """Run on every worker before a study: '' or what this worker cannot see."""
    if not os.path.isdir(runs_dir) or not os.access(runs_dir, os.W_OK | os.X_OK):
        return f"cannot write the case store {runs_dir}"
    if not os.access(exe, os.X_OK):
        return f"cannot execute {exe}"
    return ""


SCHEDULER_ADDRESS = re.compile(r"^(tcp|tls|ucx)://[^\s/]+:(\d{1,5})$")


def check_scheduler(value: str) -> str:
    """`--scheduler` as given, or InputError saying what is expected."""
    match = SCHEDULER_ADDRESS.match(value)
    if value == "local" or (match and 0 < int(match.group(2)) < 65536):
        return value
    if value.endswith(".json"):
        if not Path(value).is_file():
            raise InputError(f"--scheduler {value}: no such scheduler file (written by "
                             f"`dask scheduler --scheduler-file FILE`)")
        return value
    raise InputError(f"--scheduler: expected tcp://HOST:PORT, a scheduler file (.json) or "
                     f"'local', got '{value}'")


class DaskExecutor:
    """Tasks on a Dask cluster: an existing scheduler, a scheduler file, or a LocalCluster."""

    def __init__(self, scheduler: str, jobs: int, runs_dir: Path, exe: str) -> None:
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError("--scheduler needs Dask: apt-get install python3-distributed") from None
        self.cluster = None
        timeout = dask.config.get("distributed.comm.timeouts.connect")
        try:
            if scheduler == "local":
                self.cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                            dashboard_address=None)
                self.client = Client(self.cluster, set_as_default=False)
            elif scheduler.endswith(".json"):
                self.client = Client(scheduler_file=scheduler, timeout=timeout, set_as_default=False)
            else:
                self.client = Client(scheduler, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as e:
            raise InputError(f"--scheduler {scheduler}: cannot reach the Dask scheduler "
                             f"({str(e).splitlines()[0] if str(e) else type(e).__name__})") from None
        self.scheduler = scheduler
        self.stop_event = f"sph2phase-stop-{uuid.uuid4().hex}"
        self._futures: list = []
        self._check_workers(runs_dir, exe)

    def _check_workers(self, runs_dir: Path, exe: str) -> None:
        try:
            answers = self.client.run(check_worker, str(runs_dir), exe)
        except ModuleNotFoundError as e:
            self.close()
            raise InputError(f"--scheduler {self.scheduler}: a worker cannot import the studies "
                             f"package ({e}); start workers with PYTHONPATH=<repository>") from None
        problems = [f"{w}: {a}" for w, a in answers.items() if a]
        if problems:
            self.close()
            raise InputError(f"--scheduler {self.scheduler}: the case store must be on a "
                             f"filesystem every worker sees at the same path; {problems[0]}")
        self.workers = len(answers)

    def describe(self) -> str:
        where = "a local Dask cluster" if self.cluster else f"the Dask cluster at {self.scheduler}"
        waiting = " (no worker yet: cases wait for one)" if not self.workers else ""
        return f"{where}, {self.workers} workers{waiting}"

    def submit(self, job: Job):
        # pure=False: a case is not a pure function of its arguments (it reads the
        # case store), so Dask must neither merge nor cache submissions. If the worker
        # dies, the scheduler reschedules the task; `retries` covers a task that raised.
        future = self.client.submit(execute_on_worker, job, self.stop_event, pure=False,
                                    retries=TASK_RETRIES)
        self._futures.append(future)
        return future

    def as_completed(self, pending):
        from distributed import as_completed

        return as_completed(list(pending), loop=self.client.loop)

    def stop(self) -> None:
        from distributed import Event

        try:
            Event(self.stop_event, client=self.client).set()  # running tasks stop their sph
            self.client.cancel(self._futures)
        finally:
            self.close()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def make_executor(scheduler: str | None, jobs: int, runs_dir: Path, exe: str):
    if scheduler is None:
        return LocalExecutor(jobs)
    return DaskExecutor(check_scheduler(scheduler), jobs, runs_dir, exe)


def _task_failure(error: BaseException) -> dict | None:
    """A Dask task lost to workers dying again and again is a crashed case, not the study's end."""
    if type(error).__name__ == "KilledWorker":
        return {"status": "crashed", "reason": f"the workers running it died ({error})",
                "t_end_reached": float("nan")}
    return None


# --- a study's cases ---------------------------------------------------------------------------

def run_cases(cases: list[Case], out_root: Path, jobs: int | None = None,
              threads_per_run: int = 1, progress: bool = True, runs_dir: Path | None = None,
              record_bad_input: bool = False, scheduler: str | None = None,
              checkpoint_interval: float = DEFAULT_CHECKPOINT_INTERVAL) -> list[Result]:
    """Runs every case not already finished, `jobs` at a time; returns results in input order.

    Results go to `runs_dir` (default `out_root/runs`). With `record_bad_input`
    a case that `sph` rejects (exit code 2, e.g. a value out of range in a
    stability sweep) becomes a result with status `rejected` and the message
    as reason; otherwise it raises RejectedCase before anything runs.
    `scheduler` (tcp://HOST:PORT, a scheduler file, or 'local') runs the cases
    on a Dask cluster instead of local threads.
    """
    runs_dir = Path(runs_dir) if runs_dir is not None else Path(out_root) / "runs"
    jobs = jobs or max(1, available_cores() // threads_per_run)
    exe = str(Path(sph_executable()).resolve())
    results: list[Result | None] = [None] * len(cases)
    if progress:
        print(f"resolving {len(cases)} cases (sph run --dry-run) ...", file=sys.stderr, flush=True)
    with futures.ThreadPoolExecutor(max_workers=max(jobs, 4)) as pool:
        resolved = list(pool.map(_resolve_or_message, cases))
    pending = []
    for k, (case, (text, message)) in enumerate(zip(cases, resolved)):
        if message is not None:
            if not record_bad_input:
                raise RejectedCase(f"{case.scene} {case.label or case.sets}: {message}")
            results[k] = Result(case, runs_dir / "rejected", _rejected(message), cached=True)
            continue
        directory = runs_dir / case_key(text)
        summary = finished_summary(directory, text)
        if summary is not None:
            results[k] = Result(case, directory, summary, cached=True)
        else:
            pending.append((k, case, directory, text))
    total, done = len(cases), len(cases) - len(pending)
    rejected = sum(r is not None and r.status == "rejected" for r in results)
    # Cases that resolve to the same scene (e.g. the same point in two sweeps) run once.
    same: dict[Path, list[tuple[int, Case]]] = {}
    unique: dict[Path, tuple[Case, str]] = {}  # in case order
    for k, case, directory, text in pending:
        same.setdefault(directory, []).append((k, case))
        unique.setdefault(directory, (case, text))
    if not unique:
        if progress:
            print(f"{total} cases: {done - rejected} already done"
                  f"{f', {rejected} rejected by sph' if rejected else ''}, 0 to run",
                  file=sys.stderr, flush=True)
        return results  # type: ignore[return-value]
    runs_dir.mkdir(parents=True, exist_ok=True)
    features = sph_features(exe)
    executor = make_executor(scheduler, jobs, runs_dir.resolve(), exe)
    start = time.monotonic()
    if progress:
        print(f"{total} cases: {done - rejected} already done, "
              f"{f'{rejected} rejected by sph, ' if rejected else ''}"
              f"{len(pending)} to run on {executor.describe()}", file=sys.stderr, flush=True)
    try:
        running = {}
        for directory, (case, text) in unique.items():
            job = Job(exe, tuple(case.arguments()), str(directory.resolve()), text,
                      threads_per_run, checkpoint_interval, features.resume,
                      features.checkpoint_interval)
            running[executor.submit(job)] = directory
        finished_now = 0
        for future in executor.as_completed(running):
            directory = running[future]
            try:
                outcome = future.result()
            except Exception as e:  # noqa: BLE001 - only a task lost with its workers is kept
                failure = _task_failure(e)
                if failure is None:
                    raise
                outcome = Outcome(failure, cached=False)
            if outcome.summary.get("status") == "rejected" and not record_bad_input:
                raise RejectedCase(f"{unique[directory][0].scene}: {outcome.summary['reason']}")
            for k, case in same[directory]:
                results[k] = Result(case, directory, outcome.summary, cached=outcome.cached,
                                    resumed=outcome.resumed)
                finished_now += 1
                done += 1
                if progress:
                    elapsed = time.monotonic() - start
                    eta = elapsed / finished_now * (len(pending) - finished_now)
                    how = " (resumed)" if outcome.resumed else ""
                    print(f"[{done}/{total}] {results[k].status:<9} {case.label or case.sets}{how}"
                          f"  elapsed {elapsed:.0f}s  ETA {eta:.0f}s", file=sys.stderr, flush=True)
    except BaseException:
        # Interrupted (Ctrl-C, SIGTERM turned into KeyboardInterrupt) or a failure: stop the
        # runs in flight so no orphan keeps writing; their folders lack a finished
        # summary.json and are resumed or run again next time.
        executor.stop()
        raise
    executor.close()
    return results  # type: ignore[return-value]


def _resolve_or_message(case: Case) -> tuple[str, str | None]:
    try:
        return resolve(case), None
    except RejectedCase as e:
        return "", str(e)
