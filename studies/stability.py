"""Stability: sweeps over stiff and extreme settings, every formulation side by side.

    /usr/bin/python3 -m studies stability [--spec rising_bubble] [--sweep density_ratio]
        [--formulations NAME ...] [--out results/stability] [--jobs N] [--set key=value ...]
        [--scheduler tcp://HOST:PORT]

Each sweep of a spec varies one or two axes (density ratio, sound-speed
factor, CFL, background pressure, gas gamma, resolution, end time, ...) for
every formulation (the spec's `formulations`, else every one `sph` registers). A run's verdict is its summary.json status: `completed`,
`unstable` (the stability monitor stopped it: the reason says why and when),
`error`, or `rejected` (`sph` refused the input, e.g. a CFL beyond the range
it accepts; the reason is its message). The t_star reached shows how far an
unstable run got.

Scaled axes (the spec's [scaled] table) are in units of a reference value:
e.g. sound_speed_factor sets sound_speed_heavy = factor x U, where U is the
spec's expression evaluated on the case's resolved scene without that axis.

Writes, per spec, into <out>/<spec>/: stability_<sweep>.{csv,json,md} and
stability_<sweep>.png (heat map of t_star reached / t_end, cells annotated
with the status) per sweep, stability.{csv,json,md} (counts per sweep and
formulation) and study.json.
"""

from __future__ import annotations

import concurrent.futures as futures
import itertools
import math
import sys
import textwrap
from pathlib import Path

import numpy as np

from .common import (add_common_arguments, command_line, merge_sets, parse_sets, relative,
                     run_options, scene_or_skip, selected_specs, study_parser, write_manifest)
from .errors import InputError
from .runner import Case, RejectedCase, Result, format_value, resolve, run_cases
from .scenes import formulation_names, numeric_parameters, scene_info
from .specs import SpecError, StabilitySpec, Sweep, evaluate
from .tables import plain, write_tables
from .work_precision import dominant_limit

STUDY = "stability"
SHORT_STATUS = {"completed": "ok", "unstable": "unstable", "error": "error",
                "rejected": "rejected", "crashed": "crashed"}


def sweep_cases(spec: StabilitySpec, sweep: Sweep, formulations: list[str],
                user_sets: dict) -> list[Case]:
    """Every (formulation, axis values) of a sweep, scaled axes turned into scene values."""
    scaled_keys = [spec.scaled[a].key for a in sweep.axes if a in spec.scaled]
    plain_axes = [a for a in sweep.axes if a not in spec.scaled]
    fixed = merge_sets({"output.frame_interval": 0, **spec.sets, **sweep.sets}, user_sets,
                       ["formulation", *plain_axes, *scaled_keys])
    combos = [(f, dict(zip(sweep.axes, values)))
              for f in formulations for values in itertools.product(*sweep.axes.values())]
    bases = [Case(spec.scene, {**fixed, "formulation": f,
                               **{a: v for a, v in point.items() if a not in spec.scaled}})
             for f, point in combos]
    scales = _scales(spec, sweep, bases)
    cases = []
    for (f, point), base, scale in zip(combos, bases, scales):
        sets, label = dict(base.sets), {"formulation": f, **point}
        for axis, factor in point.items():
            if axis in spec.scaled:
                key = spec.scaled[axis].key
                value = factor * scale[axis] if scale is not None else math.nan
                if scale is not None and not math.isfinite(value):
                    raise SpecError(f"{spec.where} sweep '{sweep.name}': {axis} = {factor} times "
                                    f"{scale[axis]:g} is not a finite {key}")
                label[key] = value
                if scale is not None:
                    sets[key] = value
        cases.append(Case(spec.scene, sets, label=label))
    return cases


def _scales(spec: StabilitySpec, sweep: Sweep, bases: list[Case]) -> list[dict | None]:
    """Per case, each scaled axis's reference value (None when the base scene is bad input)."""
    scaled_axes = [a for a in sweep.axes if a in spec.scaled]
    if not scaled_axes:
        return [{} for _ in bases]

    def one(case: Case) -> dict | None:
        try:
            names = numeric_parameters(resolve(case))
        except RejectedCase:
            return None  # the case is rejected as it stands; its run will say why
        values = {}
        for a in scaled_axes:
            try:
                values[a] = evaluate(spec.scaled[a].scale, names)
            except SpecError as e:
                raise SpecError(f"{spec.where} scaled.{a}.scale: {e}") from None
        return values

    unique = {}
    for case in bases:
        unique.setdefault(_key(case), case)
    with futures.ThreadPoolExecutor(max_workers=4) as pool:
        values = dict(zip(unique, pool.map(one, unique.values())))
    return [values[_key(c)] for c in bases]


def _key(case: Case) -> tuple:
    return tuple(sorted((k, format_value(v)) for k, v in case.sets.items()))


def table_rows(spec: StabilitySpec, sweep: Sweep, results: list[Result]) -> tuple[list[dict], list[str]]:
    """One row per run; the metric columns are the union of the scene's metrics."""
    metric_keys = sorted({k for r in results for k in r.metrics})
    rows = []
    for r in results:
        s = r.summary
        t_end = _number(s.get("t_end", r.case.sets.get("t_end")))
        reached = _number(s.get("t_end_reached"))
        limit, share = dominant_limit(s.get("time_step_limits", {}))
        rows.append({
            "sweep": sweep.name, **r.case.label, "status": r.status, "t_star_reached": reached,
            "t_end": t_end, "reached_fraction": reached / t_end if t_end else math.nan,
            "reason": s.get("reason", ""), "steps": s.get("steps", ""),
            "particles": s.get("particles", ""), "wall_seconds": _number(s.get("wall_seconds")),
            "dominant_limit": limit if r.status not in ("rejected", "crashed") else "",
            **{k: _number(r.metrics.get(k)) for k in metric_keys},
            "run": relative(r.directory) if r.status != "rejected" else "",
        })
    return rows, metric_keys


def _number(value) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan


def heatmap(spec: StabilitySpec, sweep: Sweep, formulations: list[str], rows: list[dict],
            path: Path) -> None:
    """t_star reached / t_end: one axis x formulation, or one panel per formulation for two axes."""
    from . import plots  # matplotlib only when drawing: --help and tables stay quick

    axes = list(sweep.axes)
    x_axis = axes[0]
    x_values = sweep.axes[x_axis]

    def cell(formulation, point) -> tuple[float, str]:
        for row in rows:
            if row["formulation"] == formulation and all(row.get(a) == v for a, v in point.items()):
                t = row["t_star_reached"]
                text = SHORT_STATUS.get(row["status"], row["status"])
                if row["status"] != "completed" and math.isfinite(t):
                    text += f"\nt*={t:.2g}"
                return row["reached_fraction"], text
        return math.nan, "-"

    if len(axes) == 1:
        grid = [[cell(f, {x_axis: x}) for x in x_values] for f in formulations]
        panels = [("", np.array([[c[0] for c in line] for line in grid]),
                   [[c[1] for c in line] for line in grid])]
        y_label, y_values = "formulation", formulations
    else:
        y_axis = axes[1]
        y_values = sweep.axes[y_axis]
        panels = []
        for f in formulations:
            grid = [[cell(f, {x_axis: x, y_axis: y}) for x in x_values] for y in y_values]
            panels.append((f, np.array([[c[0] for c in line] for line in grid]),
                           [[c[1] for c in line] for line in grid]))
        y_label = y_axis
    title = f"{spec.scene}, sweep '{sweep.name}': t_star reached / t_end"
    plots.status_heatmap(panels, _axis_label(spec, x_axis), x_values, _axis_label(spec, y_label),
                         y_values, title, path)


def _axis_label(spec: StabilitySpec, axis: str) -> str:
    if axis in spec.scaled:
        rule = f"{spec.scaled[axis].key} = factor x {spec.scaled[axis].scale}"
        return axis + "\n" + "\n".join(textwrap.wrap(rule, 44))
    return axis


def summary_rows(sweep: Sweep, formulations: list[str], rows: list[dict]) -> list[dict]:
    out = []
    for f in formulations:
        mine = [r for r in rows if r["formulation"] == f]
        counts = {s: sum(r["status"] == s for r in mine) for s in SHORT_STATUS}
        fractions = [r["reached_fraction"] for r in mine if math.isfinite(r["reached_fraction"])]
        out.append({"sweep": sweep.name, "axes": " x ".join(sweep.axes), "formulation": f,
                    "cases": len(mine), **counts,
                    "min_reached_fraction": min(fractions, default=math.nan),
                    "first_failure": next((_point(r, sweep) for r in mine
                                           if r["status"] != "completed"), "none")})
    return out


def _point(row: dict, sweep: Sweep) -> str:
    return ", ".join(f"{a}={format_value(row[a])}" for a in sweep.axes) + f": {row['status']}"


def main(argv=None) -> int:
    parser = study_parser(STUDY, __doc__)
    add_common_arguments(parser, STUDY, STUDY)
    parser.add_argument("--sweep", action="append", default=[], metavar="NAME",
                        help="run only this sweep of the spec; repeatable (default: all)")
    parser.add_argument("--formulations", nargs="+", default=None, metavar="NAME",
                        help="override the spec's formulations (default: the spec's, else every "
                             "registered formulation)")
    args = parser.parse_args(argv)
    user_sets = parse_sets(args.set)
    options = run_options(args)
    for spec in selected_specs(STUDY, args):
        out_dir = args.out / spec.name
        command = command_line(STUDY, spec, args, Path("results") / STUDY)
        if not scene_or_skip(spec, out_dir, STUDY, command):
            continue
        sweeps = [s for s in spec.sweeps if not args.sweep or s.name in args.sweep]
        unknown = sorted(set(args.sweep) - {s.name for s in spec.sweeps})
        if unknown and len(args.spec) <= 1:
            raise InputError(f"--sweep: {spec.where} has no sweep {', '.join(unknown)}; it has "
                             f"{', '.join(s.name for s in spec.sweeps)}")
        if args.formulations:
            spec.formulations = list(args.formulations)
            spec.resolve_formulations(formulation_names())
        formulations = spec.formulations
        per_sweep = [(s, sweep_cases(spec, s, formulations, user_sets)) for s in sweeps]
        all_cases = [c for _, cs in per_sweep for c in cs]
        results = run_cases(all_cases, out_dir, record_bad_input=True, **options)
        tables, figures, summary = [], [], []
        start = 0
        for sweep, cs in per_sweep:
            mine, start = results[start:start + len(cs)], start + len(cs)
            rows, metric_keys = table_rows(spec, sweep, mine)
            scaled_keys = [spec.scaled[a].key for a in sweep.axes if a in spec.scaled]
            columns = ["formulation", *sweep.axes, *scaled_keys, "status", "t_star_reached", "t_end",
                       "reason", *metric_keys, "steps", "particles", "wall_seconds",
                       "dominant_limit", "run"]
            stem = f"stability_{sweep.name}"
            write_tables(rows, columns, out_dir, stem)
            heatmap(spec, sweep, formulations, rows, out_dir / f"{stem}.png")
            summary += summary_rows(sweep, formulations, rows)
            title = f"sweep '{sweep.name}': {' x '.join(sweep.axes)}"
            if sweep.description:
                title += f" ({sweep.description})"
            tables.append({"title": title, "file": f"{stem}.md"})
            figures.append({"title": f"t_star reached / t_end, sweep '{sweep.name}'",
                            "file": f"{stem}.png"})
            print(f"\n{STUDY} {spec.name}, {title}")
            print(plain(rows, columns[:columns.index("reason") + 1]), end="")
        summary_columns = ["sweep", "axes", "formulation", "cases", *SHORT_STATUS,
                           "min_reached_fraction", "first_failure"]
        write_tables(summary, summary_columns, out_dir, "stability")
        write_manifest(out_dir, {
            "study": STUDY, "spec": spec.name, "scene": spec.scene, "status": "done",
            "command": command, "spec_source": spec.source, "description": spec.description,
            "sweeps": [s.name for s in sweeps], "formulations": formulations,
            "sets": {**spec.sets, **user_sets}, "cases": len(results),
            "scaled": {a: {"key": s.key, "scale": s.scale, "meaning": s.meaning,
                           "scene_rule": _derived_rule(spec.scene, s.key)}
                       for a, s in spec.scaled.items()},
            "tables": [{"title": "Verdicts per sweep and formulation", "file": "stability.md"},
                       *tables],
            "figures": figures})
        print(f"tables and heat maps: {out_dir}/stability*.md, stability_*.png", file=sys.stderr)
    return 0


def _derived_rule(scene: str, key: str) -> str:
    """How the scene derives a parameter's default (from `sph list --json`), for the record."""
    info = scene_info(scene)
    entry = info.parameters.get(key, {}) if info else {}
    return str(entry.get("derived", ""))

