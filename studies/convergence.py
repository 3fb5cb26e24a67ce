"""Convergence: a resolution ladder per configuration and the observed order of the error.

    /usr/bin/python3 -m studies convergence [--spec hydrostatic] [--out results/convergence]
        [--jobs N] [--set key=value ...]

For every configuration (a combination of the spec's axes, e.g. formulation x
kernel) the spec's scene runs at each level of the ladder; the error is the
spec's metric from summary.json. The observed order p is the least-squares
slope of log(error) against log(dx) (or log(h)), with its standard error.
Runs that did not complete, or whose error is not a positive number, are left
out of the fit and named in the table.

Writes, per spec, into <out>/<spec>/: convergence.{csv,json,md} (one row per
configuration), convergence_runs.{csv,json,md} (one row per run, with the run's
folder: rerun any point by hand with `sph run <folder>/scene.toml`),
convergence.png (log-log) and study.json; `runs/` holds the cases.
"""

from __future__ import annotations

import itertools
import math
import sys
from pathlib import Path

import numpy as np

from .common import (add_common_arguments, command_line, label_text, merge_sets, parse_sets,
                     relative, run_options, scene_or_skip, selected_specs, study_parser,
                     write_manifest)
from .errors import InputError
from .fit import fit_power_law, local_orders
from .runner import Case, Result, run_cases
from .scenes import available_scenes
from .specs import ConvergenceSpec, load_spec, spec_names
from .tables import plain, write_tables

STUDY = "convergence"


def configurations(spec: ConvergenceSpec) -> list[dict]:
    """Every combination of the spec's axes, in the spec's order."""
    keys = list(spec.axes)
    return [dict(zip(keys, values)) for values in itertools.product(*spec.axes.values())]


def cases(spec: ConvergenceSpec, user_sets: dict) -> list[Case]:
    fixed = merge_sets({"output.frame_interval": 0, **spec.sets}, user_sets,
                       [*spec.axes, spec.resolution_key])
    return [Case(spec.scene, {**fixed, **config, spec.resolution_key: level},
                 label={**config, spec.resolution_key: level})
            for config in configurations(spec) for level in spec.ladder]


def run(spec: ConvergenceSpec, runs_dir: Path, user_sets: dict, options: dict) -> list[Result]:
    """Runs (or finds in the case store) every case of a convergence spec.

    `options` are the runner's keywords from the common options (common.run_options).
    """
    return run_cases(cases(spec, user_sets), runs_dir.parent, runs_dir=runs_dir, **options)


def check_metric(spec: ConvergenceSpec, results: list[Result]) -> None:
    """Fails with the metrics on offer when no finished run has the spec's metric."""
    completed = [r for r in results if r.status == "completed"]
    if completed and not any(spec.metric in r.metrics for r in completed):
        offered = sorted({k for r in completed for k in r.metrics})
        raise InputError(f"{spec.where}: metric '{spec.metric}' is not in the summary.json "
                         f"metrics of scene '{spec.scene}'; it has: {', '.join(offered) or 'none'}")


def error_of(result: Result, metric: str) -> float:
    value = result.metrics.get(metric)
    return float(value) if isinstance(value, (int, float)) else float("nan")


def exclusion(result: Result, metric: str) -> str:
    """Why a run is left out of the fit ('' when it is used)."""
    if result.status != "completed":
        return result.status
    error = error_of(result, metric)
    if not math.isfinite(error):
        return "error not finite"
    if error <= 0:
        return "error is zero" if error == 0 else "error negative"
    return ""


def analyse(spec: ConvergenceSpec, results: list[Result]):
    """Rows per run and per configuration, and the fits by configuration name."""
    axis_keys = list(spec.axes)
    run_rows, fit_rows, fits = [], [], {}
    for config in configurations(spec):
        name = label_text(config, axis_keys)
        mine = [r for r in results if all(r.case.label.get(k) == v for k, v in config.items())]
        mine.sort(key=lambda r: -_spacing(r, spec.spacing))  # coarse to fine
        used = [r for r in mine if not exclusion(r, spec.metric)]
        spacing = [_spacing(r, spec.spacing) for r in used]
        errors = [error_of(r, spec.metric) for r in used]
        fit = fit_power_law(spacing, errors)
        fits[name] = (config, fit, spacing, errors)
        orders = dict(zip((id(r) for r in used), local_orders(spacing, errors)))
        for r in mine:
            s = r.summary
            run_rows.append({"configuration": name, **r.case.label, "dx": s.get("dx", math.nan),
                             "h": s.get("h", math.nan), "status": r.status,
                             "in_fit": "no: " + exclusion(r, spec.metric) if exclusion(r, spec.metric) else "yes",
                             spec.metric: error_of(r, spec.metric),
                             "local_order": orders.get(id(r), math.nan),
                             "particles": s.get("particles", ""), "steps": s.get("steps", ""),
                             "wall_seconds": s.get("wall_seconds", math.nan),
                             "t_star_reached": s.get("t_end_reached", math.nan),
                             "reason": s.get("reason", ""),
                             "run": relative(r.directory) if r.status != "rejected" else ""})
        excluded = [f"{r.case.label[spec.resolution_key]}: {exclusion(r, spec.metric)}"
                    for r in mine if exclusion(r, spec.metric)]
        levels = [r.case.label[spec.resolution_key] for r in used]
        fit_rows.append({"configuration": name, **config, "order": fit.order,
                         "order_stderr": fit.stderr, "points": fit.points,
                         "levels": ", ".join(map(str, levels)),
                         f"finest_{spec.metric}": errors[-1] if errors else math.nan,
                         "excluded": "; ".join(excluded) or "none"})
    return run_rows, fit_rows, fits


def _spacing(result: Result, key: str) -> float:
    value = result.summary.get(key)
    return float(value) if isinstance(value, (int, float)) else math.nan


def plot(spec: ConvergenceSpec, fits: dict, path: Path) -> None:
    """Log-log error against spacing: one panel per formulation (if varied), fits dashed."""
    from . import plots  # matplotlib only when drawing: --help and tables stay quick

    panel_key = "formulation" if "formulation" in spec.axes else None
    panel_values = spec.axes.get(panel_key, [None]) if panel_key else [None]
    rest = [k for k in spec.axes if k != panel_key]
    fig, axes = plots.plt.subplots(1, len(panel_values), figsize=(5.2 * len(panel_values), 4.2),
                                   squeeze=False, sharey=True, constrained_layout=True)
    for ax, panel in zip(axes[0], panel_values):
        k = 0
        for name, (config, fit, spacing, errors) in fits.items():
            if panel_key and config[panel_key] != panel:
                continue
            colour = (plots.formulation_style(config["formulation"]).colour
                      if "formulation" in config and not panel_key else f"C{k % 10}")
            marker = plots.MARKERS[k % len(plots.MARKERS)]
            label = f"{label_text(config, rest)}: {fit.describe()}"
            ax.loglog(spacing, errors, marker=marker, linestyle="none", color=colour, label=label)
            if math.isfinite(fit.order):
                xs = np.array([min(spacing), max(spacing)])
                ax.loglog(xs, fit(xs), linestyle="--", color=colour, linewidth=1)
            k += 1
        ax.set_xlabel(f"{spec.spacing} (spacing)")
        ax.set_title(str(panel) if panel is not None else spec.scene, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        plots.label_log_axes(ax)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(spec.metric)
    fig.suptitle(f"{spec.scene}: {spec.metric} against {spec.spacing}, least-squares order p ± stderr",
                 fontsize=10)
    plots.save(fig, path)


def main(argv=None) -> int:
    parser = study_parser(STUDY, __doc__)
    add_common_arguments(parser, STUDY, STUDY)
    args = parser.parse_args(argv)
    user_sets = parse_sets(args.set)
    options = run_options(args)
    for spec in selected_specs(STUDY, args):
        out_dir = args.out / spec.name
        command = command_line(STUDY, spec, args, Path("results") / STUDY)
        if not scene_or_skip(spec, out_dir, STUDY, command):
            continue
        results = run(spec, out_dir / "runs", user_sets, options)
        check_metric(spec, results)
        run_rows, fit_rows, fits = analyse(spec, results)
        axis_keys = list(spec.axes) or ["configuration"]
        fit_columns = [*axis_keys, "order", "order_stderr", "points", "levels",
                       f"finest_{spec.metric}", "excluded"]
        run_columns = [*axis_keys, spec.resolution_key, "dx", "h", "status", "in_fit",
                       spec.metric, "local_order", "particles", "steps", "wall_seconds",
                       "t_star_reached", "reason", "run"]
        write_tables(fit_rows, fit_columns, out_dir, "convergence")
        write_tables(run_rows, run_columns, out_dir, "convergence_runs")
        plot(spec, fits, out_dir / "convergence.png")
        write_manifest(out_dir, {
            "study": STUDY, "spec": spec.name, "scene": spec.scene, "status": "done",
            "command": command, "spec_source": spec.source, "description": spec.description,
            "metric": spec.metric, "resolution_key": spec.resolution_key, "ladder": spec.ladder,
            "axes": spec.axes, "sets": {**spec.sets, **user_sets}, "cases": len(results),
            "tables": [{"title": "Observed order per configuration", "file": "convergence.md"},
                       {"title": "Every run", "file": "convergence_runs.md"}],
            "figures": [{"title": f"{spec.metric} against {spec.spacing}",
                         "file": "convergence.png"}],
            "axis_keys": list(spec.axes)})
        print(f"\n{STUDY} {spec.name}: {spec.scene}, {spec.metric} against {spec.spacing}")
        print(plain(fit_rows, fit_columns), end="")
        print(f"tables: {out_dir}/convergence.md, convergence_runs.md; figure: "
              f"{out_dir}/convergence.png", file=sys.stderr)
    if not args.spec:
        hint_unspecified_scenes()
    return 0


def hint_unspecified_scenes() -> None:
    """Names the scenes that have no convergence spec yet, so a new scene is not overlooked."""
    covered = {load_spec(STUDY, name).scene for name in spec_names(STUDY)}
    missing = sorted(set(available_scenes()) - covered)
    if missing:
        print(f"scenes without a convergence spec: {', '.join(missing)} (add "
              f"studies/specs/{STUDY}/<scene>.toml naming its error metric; see docs/studies.md)",
              file=sys.stderr)

