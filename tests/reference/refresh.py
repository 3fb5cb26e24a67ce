"""Rewrites the stored reference outputs from the current build (see cases.py).

    /usr/bin/python3 -m tests.reference.refresh [--only NAME ...] [--add-isa]

Stores each case's scene.toml, diagnostics.csv and the SHA-256 of its final
frame (raw binary doubles: the whole state, bit for bit), in the set of this
machine's instruction set (isa.py). A refresh for an intended change drops the
refreshed cases' outputs of every other instruction set (they no longer hold:
those machines then skip the case until they refresh it). `--add-isa` records a
set for an instruction set not stored yet, from the unchanged code, of every case
(not with --only); it refuses to touch a set that exists.
"""

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from tests.reference.cases import CASES, assignments
from tests.reference.isa import add_set, machine_isa, new_set_dir, reference_sets, set_dir

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def final_frame_digest(out: Path) -> str:
    frames = sorted((out / "frames").glob("frame_*.vtu"))
    return hashlib.sha256(frames[-1].read_bytes()).hexdigest()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--only", nargs="+", default=list(CASES))
    parser.add_argument("--add-isa", action="store_true",
                        help="record a set for this machine's instruction set, which has none yet")
    args = parser.parse_args()
    unknown = [n for n in args.only if n not in CASES]
    if unknown:
        print(f"refresh: --only: no case {', '.join(unknown)}; the cases are {', '.join(CASES)}",
              file=sys.stderr)
        return 2
    if args.add_isa and set(args.only) != set(CASES):
        # A listed set is the reference of every case on its machines: it must hold them all.
        print("refresh: --add-isa records every case; it does not take --only", file=sys.stderr)
        return 2
    exe = os.environ.get("SPH_EXE") or str(ROOT / "build" / "release" / "solver" / "app" / "sph")
    isa = machine_isa()
    directory = set_dir(isa)
    if args.add_isa:
        if directory is not None:
            print(f"refresh: --add-isa: a set for {isa} exists (in <case>/{directory})", file=sys.stderr)
            return 2
        directory = new_set_dir(isa)
    elif directory is None:
        print(f"refresh: no reference set for this machine's instruction set {isa}; "
              "record one from the unchanged code with --add-isa", file=sys.stderr)
        return 2
    others = [s["dir"] for s in reference_sets() if s["dir"] != directory]
    for name in args.only:
        scene, sets = CASES[name]
        case = HERE / name
        # A new set runs what the test runs, the stored scene; a refresh rewrites the scene too.
        source = [str(case / "scene.toml")] if args.add_isa else ["--scene", scene, *assignments(sets)]
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([exe, "run", *source, "--out", tmp, "--quiet", "--threads", "2"],
                           check=True, capture_output=True, text=True)
            target = case / directory
            target.mkdir(parents=True, exist_ok=True)
            if not args.add_isa:
                shutil.copyfile(Path(tmp) / "scene.toml", case / "scene.toml")
            shutil.copyfile(Path(tmp) / "diagnostics.csv", target / "diagnostics.csv")
            (target / "final_frame.sha256").write_text(final_frame_digest(Path(tmp)) + "\n")
            if not args.add_isa:
                for other in others:
                    for f in ("diagnostics.csv", "final_frame.sha256"):
                        (case / other / f).unlink(missing_ok=True)
        print(f"refreshed {name}")
    if args.add_isa:
        add_set(isa, directory)  # last: a set is listed once every case of it is stored
    return 0


if __name__ == "__main__":
    sys.exit(main())
