"""What every study command shares: options, spec selection, the manifest of its outputs.

Each study writes, per spec, a folder `<out>/<spec>/` with its tables, figures,
the case store `runs/` and `study.json`: the manifest (what was run, with which
command, which tables and figures it produced, or why it was skipped) that
`python3 -m studies report` collects.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import json
import math
import os
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

from .errors import InputError
from .runner import DEFAULT_CHECKPOINT_INTERVAL, check_scheduler, sph_executable
from .scenes import formulation_names, missing_scene_message, scene_info
from .specs import load_spec, spec_names
from .tables import write_atomically

PYTHON = "/usr/bin/python3"


class StudyParser(argparse.ArgumentParser):
    """argparse, but a bad option is one line (and exit code 2), like every other bad input."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def study_parser(study: str, doc: str) -> StudyParser:
    return StudyParser(prog=f"python3 -m studies {study}", description=doc,
                       formatter_class=argparse.RawDescriptionHelpFormatter)


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def positive_number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got '{text}'") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite positive number, got {text}")
    return value


def seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got '{text}'") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds >= 0, got {text}")
    return value


def add_common_arguments(parser: argparse.ArgumentParser, study: str, spec_study: str) -> None:
    parser.add_argument("--spec", action="append", default=[], metavar="NAME|PATH",
                        help=f"a ready spec ({', '.join(spec_names(spec_study)) or 'none'}) or a "
                             f"TOML file; repeatable; default: every ready spec")
    parser.add_argument("--list-specs", action="store_true", help="list the ready specs and exit")
    parser.add_argument("--out", type=Path, default=Path("results") / study,
                        help=f"output folder; each spec writes <out>/<spec>/ (default results/{study})")
    parser.add_argument("--jobs", type=positive_int, default=None,
                        help="cases run at once, one thread each (default: the number of cores; "
                             "with --scheduler local: the workers)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="extra scene parameter for every case, over the spec's own; repeatable")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT|FILE.json|local",
                        help="run the cases on a Dask cluster: its scheduler's address or "
                             "scheduler file, or 'local' for a cluster on this machine "
                             "(default: local processes, no Dask)")
    parser.add_argument("--checkpoint-interval", type=seconds, default=DEFAULT_CHECKPOINT_INTERVAL,
                        metavar="SECONDS",
                        help=f"wall seconds between checkpoints of every run, from which an "
                             f"interrupted case resumes (default {DEFAULT_CHECKPOINT_INTERVAL:g}; "
                             f"0: none; ignored by an sph without checkpoints)")


def run_options(args) -> dict:
    """The runner's keywords from the common options: run_cases(..., **run_options(args))."""
    if args.scheduler is not None:
        check_scheduler(args.scheduler)
    return {"jobs": args.jobs, "progress": not args.quiet, "scheduler": args.scheduler,
            "checkpoint_interval": args.checkpoint_interval}


def parse_value(text: str):
    """A value as `sph --set` reads it: TOML (`0.1`, `inf`, `true`, `[1, 2]`), else the text."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except (tomllib.TOMLDecodeError, RecursionError):
        return text


def parse_sets(items: list[str]) -> dict:
    """`--set key=value` options as a dict; values read as TOML like `sph` does."""
    sets = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--set: expected key=value, got '{item}'")
        sets[key.strip()] = parse_value(text)
    return sets


def prepare_out(out: Path) -> None:
    """The output folder exists and can be written, or one line says why not."""
    try:
        Path(out).mkdir(parents=True, exist_ok=True)
        probe = Path(out) / f".write-test-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
    except OSError as e:
        raise InputError(f"--out {out}: cannot write there ({e.strerror or e})") from None


def selected_specs(study: str, args) -> list:
    """The specs to run: those named with --spec, else every ready spec of the study."""
    if args.list_specs:
        for name in spec_names(study):
            spec = load_spec(study, name)
            print(f"{name:<24} scene {spec.scene:<18} {spec.description}")
        raise SystemExit(0)
    sources = args.spec or spec_names(study)
    specs = [load_spec(study, s) for s in sources]
    prepare_out(args.out)
    return specs


def scene_or_skip(spec, out_dir: Path, study: str, command: str) -> bool:
    """True when the spec's scene exists (formulations then resolved); else records why it is skipped."""
    scene = scene_info(spec.scene)
    if scene is None:
        message = missing_scene_message(spec.scene)
        print(f"{study} {spec.name}: skipped: {message}", file=sys.stderr)
        write_manifest(out_dir, {"study": study, "spec": spec.name, "scene": spec.scene,
                                 "status": "skipped", "message": message, "command": command,
                                 "spec_source": spec.source, "description": spec.description,
                                 "tables": [], "figures": []})
        return False
    spec.check_against(scene)
    spec.resolve_formulations(formulation_names())
    return True


def command_line(study: str, spec, args, default_out: Path, extra: list[str] = ()) -> str:
    """The command that regenerates one spec's results, for the manifest and figure captions."""
    parts = [PYTHON, "-m", "studies", study, "--spec",
             spec.name if spec.source.startswith("studies/specs/") else spec.source]
    if Path(args.out) != default_out:
        parts += ["--out", str(args.out)]
    for item in args.set:
        parts += ["--set", item]
    return shlex.join([*parts, *extra])


def source_revision() -> str:
    """`git describe` of the studies' source tree, so a result names the code that made it."""
    try:
        proc = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True,
                              text=True, cwd=Path(__file__).resolve().parent, timeout=10)
        return proc.stdout.strip() or "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def executable_digest() -> str:
    """SHA-256 of the `sph` the study ran (SPH_EXE or the build's): the source revision names
    the studies' tree, which need not be the code the binary was built from."""
    try:
        return hashlib.sha256(Path(sph_executable()).read_bytes()).hexdigest()
    except (OSError, SystemExit):
        return "unknown"


def write_manifest(out_dir: Path, manifest: dict) -> None:
    manifest = {**manifest, "created": _dt.datetime.now().isoformat(timespec="seconds"),
                "revision": source_revision(), "executable_sha256": executable_digest()}
    write_atomically(Path(out_dir) / "study.json", json.dumps(manifest, indent=2, default=str) + "\n")


def merge_sets(spec_sets: dict, user_sets: dict, axes) -> dict:
    """Spec values, then the user's --set; an axis of the study cannot be overridden."""
    clash = sorted(set(user_sets) & set(axes))
    if clash:
        raise InputError(f"--set {', '.join(clash)}: varied by the study (an axis of the spec); "
                         f"edit the spec's axes instead")
    return {**spec_sets, **user_sets}


def label_text(label: dict, keys) -> str:
    """A configuration's name in tables and legends: its axis values joined by ' / '."""
    return " / ".join(str(label[k]) for k in keys) if keys else "default"


def relative(path: Path) -> str:
    """A path as tables show it: relative to the working folder when inside it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)

