"""Bad input to the studies ends with one line and exit code 2, never a traceback.

Every fault a user can make in a spec file or on the command line: the line
names the spec file (or the option), the key, and what was expected. Nothing
runs (a spec fault is found before the first case), so the whole file takes
a few seconds.
"""

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

STABILITY = """
scene = "hydrostatic"
[set]
resolution = 8
t_end = 0.1
[scaled.sound_speed_factor]
key = "sound_speed_heavy"
scale = {scale}
[[sweeps]]
name = "sound_speed"
axes = {{ sound_speed_factor = [5, 10] }}
"""

CONVERGENCE = """
scene = "hydrostatic"
{extra}
metric = "pressure_error_l2"
resolution_key = "resolution"
ladder = {ladder}
[set]
t_end = 0.1
"""

SWEEP = """
scene = "hydrostatic"
{extra}
[set]
t_end = 0.1
[axes]
resolution = {resolution}
"""


def one_line(outcome) -> str:
    """The single line of stderr (asserting there is exactly one and no traceback)."""
    lines = outcome.stderr.strip().splitlines()
    assert "Traceback" not in outcome.stderr, outcome.stderr
    assert len(lines) == 1, outcome.stderr
    return lines[0]


def bad(studies, *args, expect: list[str]):
    outcome = studies(*args, check=False)
    assert outcome.returncode == 2, (outcome.returncode, outcome.stderr)
    line = one_line(outcome)
    for text in expect:
        assert text in line, (text, line)
    return line


SPEC_FAULTS = {
    # name: (study, spec text, what the line must say besides the file's name)
    "scale overflows": ("stability", STABILITY.format(scale='"9**9**9**9"'),
                        ["scaled.sound_speed_factor.scale", "9**9**9**9", "finite positive number"]),
    "scale of the wrong type": ("stability", STABILITY.format(scale="[1, 2]"),
                                ["'scale' must be an arithmetic expression", "got [1, 2]"]),
    "scale beyond any float": ("stability", STABILITY.format(scale="1e400"),
                               ["'scale' must be", "finite number", "got inf"]),
    "scale is code": ("stability", STABILITY.format(scale='"__import__(\'os\').getcwd()"'),
                      ["scaled.sound_speed_factor.scale", "only numbers, parameter names"]),
    "scale is negative": ("stability", STABILITY.format(scale='"-sqrt(g)"'),
                          ["scaled.sound_speed_factor.scale", "evaluates to -1.0"]),
    "scale is huge text": ("stability", STABILITY.format(scale='"' + "1+" * 400 + '1"'),
                           ["at most 500 characters"]),
    "ladder holds text": ("convergence", CONVERGENCE.format(extra="", ladder='[8, "ten", 12, 16]'),
                          ["'ladder' must be a list of at least 4 distinct finite numbers"]),
    "ladder too short": ("convergence", CONVERGENCE.format(extra="", ladder="[8, 10]"),
                         ["'ladder' needs at least 4 levels"]),
    "sweep is not a table": ("stability", 'scene = "hydrostatic"\nsweeps = [1]\n',
                             ["sweeps[0]: expected a table, got 1"]),
    "targets hold text": ("convergence", CONVERGENCE.format(extra='targets = ["small"]',
                                                            ladder="[8, 10, 12, 16]"),
                          ["'targets' must be a list of finite positive numbers"]),
    "description is a number": ("hydrostatic", SWEEP.format(extra="description = 5",
                                                           resolution="[8]"),
                                ["'description' must be a string, got 5"]),
    "axis values are tables": ("hydrostatic", SWEEP.format(extra="", resolution="[{ a = 1 }]"),
                               ["axis 'resolution'", "values must be strings, numbers"]),
    "too many cases": ("hydrostatic", SWEEP.format(extra="", resolution=str(list(range(1000))))
                       + "density_ratio = " + str([0.5] * 1000) + "\n",
                       ["1000000 cases; expected at most 10000"]),
    "unknown formulation": ("hydrostatic", SWEEP.format(extra='formulations = ["nope"]',
                                                        resolution="[8]"),
                            ["formulation 'nope' is not registered in this sph"]),
    "formulations not a list": ("hydrostatic", SWEEP.format(extra='formulations = "monaghan"',
                                                            resolution="[8]"),
                                ["'formulations' must be a non-empty list of distinct names"]),
    "unknown parameter": ("hydrostatic", SWEEP.format(extra="", resolution="[8]")
                          .replace("t_end", "t_ends"),
                          ["t_ends is not a parameter of scene 'hydrostatic'"]),
    "unknown key": ("hydrostatic", SWEEP.format(extra="analyses = 1", resolution="[8]"),
                    ["unknown key analyses"]),
    "unknown analysis": ("hydrostatic", SWEEP.format(extra='analysis = "plot"', resolution="[8]"),
                         ["'analysis' must be one of table, got 'plot'"]),
    "TOML syntax": ("hydrostatic", "scene = = 1\n", ["TOML syntax error"]),
    "nested too deeply": ("hydrostatic", "a = " + "[" * 50_000 + "]" * 50_000 + "\n",
                          ["nested too deeply"]),
}


@pytest.mark.parametrize("fault", sorted(SPEC_FAULTS))
def test_a_faulty_spec_is_one_line_naming_the_file_and_the_key(sph, studies, tmp_path, fault):
    study, text, expect = SPEC_FAULTS[fault]
    spec = tmp_path / "faulty.toml"
    spec.write_text(text)
    bad(studies, study, "--spec", spec, "--out", tmp_path / "out", expect=["faulty", *expect])
    assert not (tmp_path / "out" / "faulty" / "runs").exists()  # nothing ran


def test_a_binary_or_huge_spec_file_is_refused_by_the_real_command(sph, tmp_path):
    # Through the interpreter, as a user would meet it: no traceback anywhere.
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    huge = tmp_path / "huge.toml"
    huge.write_text("# " + "x" * 1_100_000 + "\n")
    for spec, expect in ((binary, "not UTF-8 text"), (huge, "larger than 1000000 bytes")):
        proc = subprocess.run([sys.executable, "-m", "studies", "stability", "--spec", str(spec),
                               "--out", str(tmp_path / "out")], cwd=ROOT, capture_output=True,
                              text=True, timeout=60, env={**os.environ, "SPH_EXE": sph_exe()})
        assert proc.returncode == 2, proc.stderr
        assert "Traceback" not in proc.stderr
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and str(spec) in lines[0] and expect in lines[0], proc.stderr


def test_a_scale_that_fails_on_the_scene_is_one_line(sph, studies, tmp_path):
    # Names a parameter, so it is evaluated per case, on the resolved scene: g / 0.
    spec = tmp_path / "zero.toml"
    spec.write_text(STABILITY.format(scale='"g / 0"'))
    bad(studies, "stability", "--spec", spec, "--out", tmp_path / "out",
        expect=["zero.toml", "scaled.sound_speed_factor.scale", "ZeroDivisionError",
                "finite positive number"])


def test_a_spec_that_is_not_a_file(sph, studies, tmp_path):
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    bad(studies, "hydrostatic", "--spec", folder, expect=["folder.toml", "not a regular file"])
    bad(studies, "hydrostatic", "--spec", tmp_path / "missing.toml", expect=["no such file"])
    bad(studies, "hydrostatic", "--spec", "nope", expect=["no hydrostatic spec named 'nope'",
                                                          "density_ratio"])


@pytest.mark.parametrize("args, expect", [
    (["--jobs", "0"], "--jobs: expected a positive integer, got 0"),
    (["--jobs", "-3"], "--jobs: expected a positive integer, got -3"),
    (["--jobs", "many"], "--jobs: expected a positive integer, got 'many'"),
    (["--checkpoint-interval", "-1"], "--checkpoint-interval: expected a finite number of seconds"),
    (["--checkpoint-interval", "nan"], "--checkpoint-interval: expected a finite number of seconds"),
    (["--set", "novalue"], "--set: expected key=value, got 'novalue'"),
    (["--set", "=3"], "--set: expected key=value, got '=3'"),
    (["--set", "resolution=9"], "--set resolution: varied by spec"),
    (["--set", "formulation=monaghan"], "--set formulation: varied by spec"),
    (["--axis", "resolution"], "--axis: expected key=value1,value2"),
    (["--axis", "cfl=0.1,0.2"], "--axis cfl: not an axis of spec"),
    (["--formulations", "nope"], "--formulations: nope not registered in this sph"),
    (["--scheduler", "somewhere"], "--scheduler: expected tcp://HOST:PORT"),
    (["--scheduler", "tcp://127.0.0.1:99999"], "--scheduler: expected tcp://HOST:PORT"),
    (["--scheduler", "missing.json"], "no such scheduler file"),
    (["--no-such-option"], "unrecognized arguments: --no-such-option"),
])
def test_a_bad_option_is_one_line(sph, studies, tmp_path, args, expect):
    spec = tmp_path / "small.toml"
    spec.write_text(SWEEP.format(extra="", resolution="[8]"))
    bad(studies, "hydrostatic", "--spec", spec, "--out", tmp_path / "out", *args, expect=[expect])


def test_other_commands_end_cleanly_on_bad_input(sph, studies, tmp_path):
    bad(studies, "nope", expect=["unknown command 'nope'"])
    bad(studies, "stability", "--spec", "hydrostatic", "--sweep", "nope", "--out", tmp_path,
        expect=["--sweep", "has no sweep nope"])
    bad(studies, "work-precision", "--targets", "-1", expect=["--targets: expected a finite positive"])
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    bad(studies, "convergence", "--spec", "hydrostatic", "--out", blocker / "sub",
        expect=["--out", "cannot write there"])
    bad(studies, "operators-plot", "--csv", tmp_path / "none.csv", "--out", tmp_path,
        expect=["--csv", "none.csv", "cannot read it"])
    binary = tmp_path / "binary.csv"
    binary.write_bytes(bytes(range(256)))
    bad(studies, "operators-plot", "--csv", binary, "--out", tmp_path, expect=["--csv", "binary.csv"])
    bad(studies, "verify-report", "--verify", tmp_path / "nothing", expect=["--verify", "verify.json"])
    notes = tmp_path / "notes.csv"
    notes.write_text("a,b\n1,2\n")
    bad(studies, "operators-plot", "--csv", notes, "--out", tmp_path,
        expect=["expected the operators.csv", "missing columns refinement"])


def test_a_case_sph_refuses_is_one_line(sph, studies, tmp_path):
    # Outside a stability sweep a refused case is bad input of the study, not a row.
    spec = tmp_path / "refused.toml"
    spec.write_text(SWEEP.format(extra="", resolution="[8]") + "cfl = [3.0]\n")
    bad(studies, "hydrostatic", "--spec", spec, "--out", tmp_path / "out", "--quiet",
        expect=["cfl: expected a number > 0 and <= 2"])


def test_an_unreachable_scheduler_is_one_line(sph, studies, tmp_path):
    pytest.importorskip("distributed", reason="python3-distributed is not installed")
    import dask.config

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec = tmp_path / "small.toml"
    spec.write_text(SWEEP.format(extra="", resolution="[8]"))
    with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):
        bad(studies, "hydrostatic", "--spec", spec, "--out", tmp_path / "out", "--quiet",
            "--scheduler", f"tcp://127.0.0.1:{port}", expect=["cannot reach the Dask scheduler"])


def sph_exe() -> str:
    return os.environ["SPH_EXE"]
