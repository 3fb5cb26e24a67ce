import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def pytest_configure(config):
    config.addinivalue_line("markers", "dask: starts a real Dask scheduler and workers on "
                                       "127.0.0.1 (about a minute); deselect with -m 'not dask'")


def sph_path() -> str:
    exe = os.environ.get("SPH_EXE") or str(ROOT / "build" / "release" / "solver" / "app" / "sph")
    if not Path(exe).exists():
        pytest.exit(f"sph executable not found at {exe}: build first", returncode=1)
    os.environ["SPH_EXE"] = exe  # for the studies package
    return exe


@pytest.fixture(scope="session")
def sph():
    exe = sph_path()

    def run(*args, check=True, timeout=600):
        proc = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=timeout)
        if check and proc.returncode != 0:
            raise AssertionError(f"sph {' '.join(map(str, args))} exited {proc.returncode}:\n{proc.stderr}")
        return proc

    return run


@dataclass
class Outcome:
    returncode: int
    stdout: str
    stderr: str


@pytest.fixture
def studies(capsys):
    """`python3 -m studies ARGS`, in this process (the `sph` runs are still subprocesses)."""
    from studies.__main__ import main as studies_main

    def run(*args, check=True):
        capsys.readouterr()
        try:
            code = studies_main([str(a) for a in args])
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
            if isinstance(e.code, str):
                print(e.code, file=sys.stderr)
        out = capsys.readouterr()
        if check and code != 0:
            raise AssertionError(f"studies {' '.join(map(str, args))} exited {code}:\n"
                                 f"{out.out}\n{out.err}")
        return Outcome(code, out.out, out.err)

    return run


class FakeSph:
    """tests/python/fake_sph.py as SPH_EXE (see its docstring), with its log of runs."""

    def __init__(self, monkeypatch, tmp_path: Path, real: str):
        self.monkeypatch = monkeypatch
        self.log_path = tmp_path / "fake_sph.log"
        monkeypatch.setenv("REAL_SPH_EXE", real)
        monkeypatch.setenv("SPH_EXE", str(Path(__file__).with_name("fake_sph.py")))
        monkeypatch.setenv("FAKE_SPH_LOG", str(self.log_path))

    def set(self, **env) -> None:
        for key, value in env.items():
            self.monkeypatch.setenv(f"FAKE_SPH_{key.upper()}", str(value))
        clear_sph_caches()

    def runs(self) -> list[list[str]]:
        """The arguments of every `sph run` (not --dry-run or --help) so far."""
        import json

        if not self.log_path.exists():
            return []
        return [json.loads(line) for line in self.log_path.read_text().splitlines()]


def clear_sph_caches() -> None:
    """What the studies remember of an sph executable (its listing, its options)."""
    from studies import runner, scenes

    scenes._listing.cache_clear()
    runner.sph_features.cache_clear()


@pytest.fixture
def fake_sph(sph, monkeypatch, tmp_path):
    clear_sph_caches()
    fake = FakeSph(monkeypatch, tmp_path, os.environ["SPH_EXE"])
    yield fake
    clear_sph_caches()
