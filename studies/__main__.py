"""sph2phase studies: one entry point for every study.

    /usr/bin/python3 -m studies convergence     [--spec NAME] [--out DIR] [--jobs N] [--set k=v ...]
    /usr/bin/python3 -m studies work-precision  [--spec NAME] [--out DIR] [--jobs N] [--set k=v ...]
    /usr/bin/python3 -m studies stability       [--spec NAME] [--sweep NAME] [--out DIR] ...
    /usr/bin/python3 -m studies report          [--results DIR] [--out docs/verification/report.md]
    /usr/bin/python3 -m studies ablation        [--spec NAME] [--out DIR] [--jobs N] [--set k=v ...]

Each command takes --help. Studies are declared by specs under studies/specs/;
see docs/studies.md.
"""

from __future__ import annotations

import importlib
import signal
import sys

COMMANDS = {
    "convergence": ("studies.convergence", "observed order of convergence per formulation and kernel"),
    "work-precision": ("studies.work_precision", "error against run time and cost; fastest configuration"),
    "stability": ("studies.stability", "stiff and extreme settings: status and t_star reached"),
    "report": ("studies.report", "collect the latest results into docs/verification/report.md"),
    "hydrostatic": ("studies.hydrostatic", "hydrostatic balance table across density ratios"),
    "surface-tension": ("studies.surface_tension", "numerical surface tension per formulation; physical models"),
    "viscosity": ("studies.viscosity", "Hysing et al. 2009 benchmark; Reynolds sweep of the rising bubble"),
    "ablation": ("studies.ablation", "formulation x stabiliser set x density ratio: which claim needs which"),
}


def _usage() -> str:
    lines = [__doc__.strip(), "", "commands:"]
    lines += [f"  {name:<16} {help_text}" for name, (_, help_text) in COMMANDS.items()]
    return "\n".join(lines)


def _terminated(signum, frame):
    raise KeyboardInterrupt  # handled like Ctrl-C: running cases are stopped, finished ones kept


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        return 0 if argv else 2
    if argv[0] not in COMMANDS:
        print(f"unknown command '{argv[0]}'\n\n{_usage()}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[argv[0]][0])
    try:
        return module.main(argv[1:])
    except KeyboardInterrupt:
        print("interrupted: finished cases are kept; run the same command again to resume",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    # A terminated study stops its running cases (see runner.run_cases) instead of orphaning them.
    signal.signal(signal.SIGTERM, _terminated)
    raise SystemExit(main())
