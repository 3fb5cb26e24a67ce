"""Hydrostatic balance of every formulation across density ratios.

    /usr/bin/python3 -m studies hydrostatic [--spec density_ratio] [--axis resolution=20,40]
        [--out results/hydrostatic] [--set t_end=20] [...the common options]

Spec studies/specs/hydrostatic/density_ratio.toml: formulation x density ratio
x resolution H/dx of the `hydrostatic` scene. Writes hydrostatic.csv/.json/.md
under <out>/<spec>/ (one row per run) and prints the table.
"""

from __future__ import annotations

from . import sweep

STUDY = "hydrostatic"
COLUMNS = ["formulation", "density_ratio", "resolution", "status", "t_star_reached",
           "pressure_error_l2", "pressure_error_max", "max_speed", "interface_drift",
           "wall_seconds", "reason"]


def table(ctx: sweep.Context) -> None:
    rows = [sweep.row(r, COLUMNS) for r in ctx.results]
    ctx.table(rows, COLUMNS, "hydrostatic", "Hydrostatic balance per formulation and density ratio")
    sweep.show(rows, COLUMNS)


ANALYSES = {"table": table}


def main(argv=None) -> int:
    return sweep.main(STUDY, __doc__, ANALYSES, argv)
