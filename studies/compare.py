"""Every registered formulation on every case of the harness: verdict, error, cost.

    /usr/bin/python3 -m studies compare [--spec hydrostatic ...] [--axis resolution=10,20]
        [--formulations NAME ...] [--out results/compare] [...the common options]

One spec per case (studies/specs/compare/*.toml): hydrostatic columns, the
interfacial wave and the rising bubble at ratios 0.5, 0.1, 0.01, 0.001,
Rayleigh-Taylor, the static drop with CSF, Hysing et al.'s cases 1 and 2, each
at two resolutions, and `sound_speed` (the bubble at ratio 0.001 with the
light phase's sound speed equal to the heavy one's: the cost Rezavand et al.'s
single artificial sound speed saves). Per spec, in <out>/<spec>/: cells.csv/
.json/.md (one row per run: verdict, error metric and what it is measured
against, wall time, particle-steps), verdicts.png (heat map of t_star
reached / t_end) and work_precision.png (error against particle-steps).
Across the specs that have run: <out>/comparison.csv/.json/.md.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from . import sweep
from .tables import write_tables

STUDY = "compare"

# Per scene: the error metric and what it is measured against. `relative_to_reference`
# metrics have no exact answer: they compare with colagrossi_landrini (the seed paper's
# formulation) at the same point, which says how far the formulations disagree, not who is right.
METRICS = {
    "hydrostatic": ("pressure_error_l2", "exact hydrostatic pressure (L2 / rho_heavy g H)"),
    "interfacial_wave": ("omega_error_abs", "linear theory |omega/omega_theory - 1|"),
    "static_drop": ("laplace_error", "Laplace law |dp R / sigma - 1|"),
    "hysing_bubble": ("y_centroid_t3_error", "MooNMD y_c(t = 3) (or, t_end < 3, its largest rise "
                      "velocity), Hysing et al. 2009, relative"),
    "rising_bubble": ("centroid_rise_vs_cl",
                      "no exact answer: |rise / rise_CL - 1| against colagrossi_landrini"),
    "rayleigh_taylor": ("finger_length_vs_cl",
                        "no exact answer: |L / L_CL - 1|, L = y_bubble - y_spike, against "
                        "colagrossi_landrini"),
}
REFERENCE_FORMULATION = "colagrossi_landrini"
POINT_KEYS = ("test_case", "density_ratio", "sound_speed_light", "resolution")
COLUMNS = ["case", "formulation", "test_case", "density_ratio", "sound_speed_light", "resolution",
           "verdict", "status", "t_star_reached", "t_end", "error_metric", "error", "particles",
           "steps", "particle_steps", "wall_seconds", "reason", "run"]


def _raw_metric(scene: str, metrics: dict):
    """The scene's own figure before any comparison (None where the run did not produce it)."""
    if scene == "static_drop":
        jump, laplace = metrics.get("pressure_jump"), metrics.get("laplace_jump")
        return abs(jump / laplace - 1.0) if jump is not None and laplace else None
    if scene == "hysing_bubble":  # y_c(3) needs t_end >= 3; a shorter run: the rise velocity
        e = metrics.get("y_centroid_t3_relative_error")
        if e is None:
            e = metrics.get("rise_velocity_max_relative_error")
        return abs(e) if e is not None else None
    if scene == "rising_bubble":
        return metrics.get("centroid_rise")
    if scene == "rayleigh_taylor":
        b, s = metrics.get("y_bubble"), metrics.get("y_spike")
        return b - s if b is not None and s is not None else None
    return metrics.get(METRICS[scene][0])


def _finite(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def cell_rows(ctx: sweep.Context) -> list[dict]:
    scene = ctx.spec.scene
    metric, _ = METRICS[scene]
    rows = []
    for r in ctx.results:
        s = r.summary
        status = r.status
        row = {"case": ctx.spec.name, "formulation": r.case.label["formulation"], "status": status,
               "t_star_reached": s.get("t_end_reached"), "t_end": s.get("t_end"),
               "error_metric": metric, "particles": s.get("particles"), "steps": s.get("steps"),
               "wall_seconds": s.get("wall_seconds"), "reason": s.get("reason") or "",
               "run": str(r.directory)}
        for k in POINT_KEYS:  # the varied keys, and the density ratio of every case
            v = r.case.label.get(k, ctx.value(r, k) if k == "density_ratio" else None)
            if v is not None:
                row[k] = v
        if _finite(row["particles"]) and _finite(row["steps"]):
            row["particle_steps"] = row["particles"] * row["steps"]
        t = row["t_star_reached"]
        row["verdict"] = ("completed" if status == "completed" else
                          f"{status} at t* {t:.3g}" if _finite(t) else status)
        # A metric is read only from a run that reached its end: an unstable run's last
        # values describe the blow-up, not the case.
        row["_raw"] = _raw_metric(scene, r.metrics) if status == "completed" else None
        if scene == "hysing_bubble" and r.metrics.get("y_centroid_t3_relative_error") is None:
            row["error_metric"] = "rise_velocity_max_error"  # against MooNMD's, relative
        rows.append(row)
    raws = [row.pop("_raw") for row in rows]
    for row, raw in zip(rows, raws):
        if scene in ("rising_bubble", "rayleigh_taylor"):
            ref = [q for q, _ in zip(rows, raws) if q["formulation"] == REFERENCE_FORMULATION
                   and all(q.get(k) == row.get(k) for k in POINT_KEYS)]
            ref_raw = raws[rows.index(ref[0])] if ref else None
            raw = abs(raw / ref_raw - 1.0) if _finite(raw) and _finite(ref_raw) and ref_raw else None
        row["error"] = raw if _finite(raw) else ""
        if row["status"] == "completed" and row["error"] == "":
            row["reason"] = f"completed, but the scene measured no {row['error_metric']}"
    return rows


def _columns(rows: list[dict]) -> list[str]:
    return [c for c in COLUMNS if any(c in r and r[c] not in ("", None) for r in rows)
            or c in ("verdict", "error")]


def _point_label(row: dict) -> str:
    parts = []
    if "test_case" in row:
        parts.append(f"case {row['test_case']}")
    if "density_ratio" in row:
        parts.append(f"r {row['density_ratio']:g}")
    if "sound_speed_light" in row:
        parts.append(f"c_l {row['sound_speed_light']:g}")
    parts.append(f"n {row['resolution']}")
    return "\n".join(parts)


def verdict_heatmap(ctx: sweep.Context, rows: list[dict]) -> None:
    import numpy as np

    from .plots import status_heatmap

    formulations = ctx.formulations
    points = list(dict.fromkeys(_point_label(r) for r in rows))
    fraction = np.full((len(formulations), len(points)), np.nan)
    text = [["" for _ in points] for _ in formulations]
    for r in rows:
        iy, ix = formulations.index(r["formulation"]), points.index(_point_label(r))
        t, t_end = r.get("t_star_reached"), r.get("t_end")
        if _finite(t) and _finite(t_end) and t_end > 0:
            fraction[iy, ix] = min(t / t_end, 1.0)
        e = r.get("error")
        text[iy][ix] = ("ok" if r["status"] == "completed" else
                        f"{r['status'][:5]}\n{t:.2g}" if _finite(t) else r["status"][:5])
        if _finite(e):
            text[iy][ix] += f"\n{e:.2g}"
    path = ctx.out / "verdicts.png"
    status_heatmap([(ctx.spec.name, fraction, text)], "point", points, "formulation",
                   formulations, f"{ctx.spec.name}: verdict (cell: status, error "
                   f"{METRICS[ctx.spec.scene][0]})", path)
    ctx.figures.append({"title": f"{ctx.spec.name}: verdicts", "file": "verdicts.png"})


def work_precision(ctx: sweep.Context, rows: list[dict]) -> None:
    """Error against particle-steps: one panel per point but the resolution (density ratio,
    test case), one line per formulation through its resolutions."""
    from .plots import formulation_style, label_log_axes, plt

    usable = [r for r in rows if _finite(r.get("error")) and r["error"] > 0
              and _finite(r.get("particle_steps"))]
    if not usable:
        return
    panel_keys = [k for k in POINT_KEYS if k != "resolution"]
    panels = list(dict.fromkeys(tuple(r.get(k) for k in panel_keys) for r in usable))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels) + 0.6, 3.8),
                             squeeze=False)
    for ax, panel in zip(axes[0], panels):
        mine_panel = [r for r in usable if tuple(r.get(k) for k in panel_keys) == panel]
        for f in ctx.formulations:
            style = formulation_style(f)
            mine = sorted((r for r in mine_panel if r["formulation"] == f),
                          key=lambda r: r["particle_steps"])
            if mine:
                ax.loglog([r["particle_steps"] for r in mine], [r["error"] for r in mine],
                          marker=style.marker, color=style.colour, label=style.label)
        ax.set_title(", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in zip(panel_keys, panel) if v is not None), fontsize=8)
        ax.set_xlabel("particle-steps")
        label_log_axes(ax)
    axes[0][0].set_ylabel(METRICS[ctx.spec.scene][0])
    handles = {h.get_label(): h for ax in axes[0] for h in ax.get_lines()}
    axes[0][0].legend(list(handles.values()), list(handles), fontsize=6)
    fig.suptitle(f"{ctx.spec.name}: {METRICS[ctx.spec.scene][1]}", fontsize=8)
    fig.tight_layout()
    ctx.figure(fig, "work_precision.png", f"{ctx.spec.name}: error against particle-steps")


def cells(ctx: sweep.Context) -> None:
    rows = cell_rows(ctx)
    columns = _columns(rows)
    ctx.table(rows, columns, "cells", f"{ctx.spec.name}: verdict, error and cost per run")
    shown = [c for c in columns if c not in ("run", "reason", "case", "error_metric", "t_end")]
    sweep.show(rows, shown)
    verdict_heatmap(ctx, rows)
    work_precision(ctx, rows)


ANALYSES = {"cells": cells}


def collect(out: Path) -> list[dict]:
    """Every spec's cells under `out`, in spec order (for the table across the cases)."""
    rows = []
    for path in sorted(out.glob("*/cells.json")):
        rows += json.loads(path.read_text())
    return rows


def main(argv=None) -> int:
    code = sweep.main(STUDY, __doc__, ANALYSES, argv)
    out = Path("results") / STUDY
    argv = list(sys.argv[1:] if argv is None else argv)
    for k, a in enumerate(argv[:-1]):  # the last --out, as argparse reads it
        if a == "--out":
            out = Path(argv[k + 1])
    rows = collect(out)
    if rows:
        columns = [c for c in COLUMNS if c != "run"]
        write_tables(rows, columns, out, "comparison")
        matrix, matrix_columns = verdict_matrix(rows)
        write_tables(matrix, matrix_columns, out, "comparison_matrix")
        print(f"tables: {out / 'comparison.md'}, {out / 'comparison_matrix.md'}", file=sys.stderr)
    return code


def verdict_matrix(rows: list[dict]) -> tuple[list[dict], list[str]]:
    """One row per (case, point), one column per formulation: `error` if the run completed
    (`-` where the scene measured none), else `unstable t*`; and the particles and the most
    steps of a completed run, the cost of the point."""
    formulations = list(dict.fromkeys(r["formulation"] for r in rows))
    points: dict = {}
    for r in rows:
        key = (r["case"], *(r.get(k, "") for k in POINT_KEYS))
        point = points.setdefault(key, {"case": r["case"], "metric": r["error_metric"],
                                        **{k: r[k] for k in POINT_KEYS if k in r}})
        e, t = r.get("error"), r.get("t_star_reached")
        if r["status"] == "completed":
            point[r["formulation"]] = f"{e:.3g}" if _finite(e) else "-"
        else:
            point[r["formulation"]] = f"{r['status']} {t:.2g}" if _finite(t) else r["status"]
        if r["status"] == "completed" and _finite(r.get("steps")):  # the cost of the point
            point["particles"] = r.get("particles")
            point["steps"] = max(point.get("steps", 0), r["steps"])
    columns = ["case", "metric", *POINT_KEYS, *formulations, "particles", "steps"]
    return list(points.values()), columns
