#!/usr/bin/python3
"""A stand-in for `sph` that adds what the solver is gaining, so the studies'
side of it is tested before (and independently of) the solver's side.

Everything it does not change is the real sph ($REAL_SPH_EXE): the runs are real.

FAKE_SPH_LISTING=object  `list --json` prints the object form
                         {"scenes", "formulations", "kernels", "integrators", ...}
FAKE_SPH_FORMULATIONS    with it, extra formulation names (comma-separated) to list
FAKE_SPH_CHECKPOINTS=1   `run --help` lists --resume and --checkpoint-interval, and:
  FAKE_SPH_FRESH=complete   a fresh run completes (the default)
  FAKE_SPH_FRESH=interrupt  a fresh run ends `interrupted` and leaves checkpoint.bin
  FAKE_SPH_FRESH=die        a fresh run leaves checkpoint.bin and no summary.json, exit 137
  FAKE_SPH_RESUME=complete  `run --resume DIR` completes from DIR/scene.toml (the default);
                            a checkpoint.bin reading "damaged" is refused with exit code 2
  FAKE_SPH_RESUME=interrupt `run --resume DIR` ends `interrupted` again
FAKE_SPH_CHECKPOINTS=0   `run --help` lists neither option, whatever the real sph offers
FAKE_SPH_LOG             every `run` that is not --dry-run/--help appends its arguments (JSON)
"""

import json
import os
import subprocess
import sys
from pathlib import Path

REAL = os.environ["REAL_SPH_EXE"]
ARGS = sys.argv[1:]


def real(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([REAL, *args], **kw)


def listing() -> None:
    data = json.loads(real("list", "--json", capture_output=True, text=True, check=True).stdout)
    scenes = data["scenes"] if isinstance(data, dict) else data

    def choices(key):
        for p in scenes[0]["parameters"]:
            if p["key"] == key:
                return p["choices"]
        return []

    extra = [n for n in os.environ.get("FAKE_SPH_FORMULATIONS", "").split(",") if n]
    print(json.dumps({
        "scenes": scenes,
        "formulations": [{"name": n, "description": f"{n} (listed by the fake sph)",
                          "equations": "", "reference": ""} for n in choices("formulation") + extra],
        "kernels": [{"name": n, "description": "", "support_factor": 2.0} for n in choices("kernel")],
        "integrators": [{"name": n, "description": "", "evaluations_per_step": 1}
                        for n in choices("integrator")],
        "verification_cases": [{"name": "operators", "summary": ""}],
    }))


def without(args: list, option: str, takes_value: bool) -> tuple[list, str | None]:
    if option not in args:
        return args, None
    k = args.index(option)
    value = args[k + 1] if takes_value else None
    return args[:k] + args[k + 1 + takes_value:], value


def interrupt(directory: Path) -> None:
    summary = json.loads((directory / "summary.json").read_text())
    summary["status"] = "interrupted"
    (directory / "summary.json").write_text(json.dumps(summary))
    (directory / "checkpoint.bin").write_text("state")


def run() -> int:
    if os.environ.get("FAKE_SPH_LOG"):
        with open(os.environ["FAKE_SPH_LOG"], "a") as log:
            log.write(json.dumps(ARGS) + "\n")
    args, _ = without(ARGS[1:], "--checkpoint-interval", True)
    args, resume = without(args, "--resume", True)
    if resume is not None:
        directory = Path(resume)
        checkpoint = directory / "checkpoint.bin"
        if not checkpoint.exists() or checkpoint.read_text() == "damaged":
            print(f"sph: error: {checkpoint}: not a checkpoint of this build", file=sys.stderr)
            return 2
        code = real("run", str(directory / "scene.toml"), "--out", str(directory), *args).returncode
        if os.environ.get("FAKE_SPH_RESUME") == "interrupt":
            interrupt(directory)
        return code
    code = real("run", *args).returncode
    directory = Path(args[args.index("--out") + 1])
    mode = os.environ.get("FAKE_SPH_FRESH", "complete")
    if mode == "interrupt":
        interrupt(directory)
    elif mode == "die":
        (directory / "summary.json").unlink()
        (directory / "checkpoint.bin").write_text("state")
        return 137
    return code


def main() -> int:
    if ARGS[:2] == ["list", "--json"] and os.environ.get("FAKE_SPH_LISTING") == "object":
        listing()
        return 0
    checkpoints = os.environ.get("FAKE_SPH_CHECKPOINTS")
    if checkpoints is not None and ARGS[:1] == ["run"]:
        if "--help" in ARGS:
            text = real(*ARGS, capture_output=True, text=True).stdout
            lines = [line for line in text.splitlines()
                     if "--resume" not in line and "--checkpoint-interval" not in line]
            if checkpoints == "1":
                lines += ["  --resume DIR                continue an interrupted run from DIR",
                          "  --checkpoint-interval FLOAT seconds between checkpoints"]
            print("\n".join(lines))
            return 0
        if "--dry-run" not in ARGS:
            return run() if checkpoints == "1" else _logged_real()
    os.execv(REAL, [REAL, *ARGS])


def _logged_real() -> int:
    if os.environ.get("FAKE_SPH_LOG"):
        with open(os.environ["FAKE_SPH_LOG"], "a") as log:
            log.write(json.dumps(ARGS) + "\n")
    return real(*ARGS).returncode


if __name__ == "__main__":
    sys.exit(main())
