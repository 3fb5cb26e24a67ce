"""Work-precision: error against run time for every configuration of a convergence study.

    /usr/bin/python3 -m studies work-precision [--spec hydrostatic] [--from results/convergence]
        [--out results/work-precision] [--targets 1e-2 5e-3] [--jobs N] [--set key=value ...]

Takes the cases of a convergence spec from that study's case store
(<from>/<spec>/runs; cases not there yet are run first, so this command also
works alone) and plots the error against wall time and against a
machine-independent cost, particles x right-hand-side evaluations (=
particles x steps x evaluations per step), every configuration on one plot.
A configuration is better where its curve lies lower-left.

For each configuration it names the dominant cost (how particles and steps
grow with resolution, and the time-step limit that bounded most steps:
acoustic, force or viscous), and for a few target errors E it reports the
configuration that reached error <= E in the least wall time.

Writes, per spec, into <out>/<spec>/: work_precision.{csv,json,md} (one row per
configuration), fastest.{csv,json,md}, work_precision_runs.{csv,json,md},
work_precision.png and study.json.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from . import convergence
from .common import (add_common_arguments, command_line, label_text, parse_sets,
                     positive_number, relative, run_options, scene_or_skip, selected_specs,
                     study_parser, write_manifest)
from .fit import fit_power_law
from .runner import Result
from .specs import ConvergenceSpec
from .tables import plain, write_tables

STUDY = "work-precision"
LIMITS = ("acoustic", "force", "viscous")


def dominant_limit(limits: dict) -> tuple[str, float]:
    """The time-step limit that bounded most steps, and the share of steps it bounded."""
    counts = {k: float(limits.get(k, 0) or 0) for k in LIMITS}
    total = sum(counts.values())
    if total == 0:
        return "none", math.nan
    name = max(counts, key=counts.get)
    return name, counts[name] / total


def cost_of(summary: dict) -> float:
    """Particles x right-hand-side evaluations: the work, independent of the machine."""
    try:
        return float(summary["particles"]) * float(summary["evaluations"])
    except (KeyError, TypeError, ValueError):
        return math.nan


def run_rows(spec: ConvergenceSpec, results: list[Result]) -> list[dict]:
    rows = []
    for r in results:
        s = r.summary
        limit, share = dominant_limit(s.get("time_step_limits", {}))
        steps = float(s.get("steps", 0) or 0)
        rows.append({
            "configuration": label_text({k: r.case.label[k] for k in spec.axes}, list(spec.axes)),
            **r.case.label, "status": r.status, "usable": not convergence.exclusion(r, spec.metric),
            spec.metric: convergence.error_of(r, spec.metric),
            "wall_seconds": float(s.get("wall_seconds", math.nan)),
            "particles": s.get("particles", math.nan), "steps": s.get("steps", math.nan),
            "evaluations_per_step": float(s.get("evaluations", math.nan)) / steps if steps else math.nan,
            "particle_evaluations": cost_of(s), "pair_interactions": s.get("pair_interactions", math.nan),
            "dominant_limit": limit, "limit_share": share,
            "dx": s.get("dx", math.nan), "run": relative(r.directory),
        })
    return rows


def _exponent(x, y) -> float:
    """Slope of log(y) against log(x) (nan when it cannot be fitted)."""
    return fit_power_law(x, y).order


def configuration_rows(spec: ConvergenceSpec, rows: list[dict]) -> list[dict]:
    """Per configuration: how error and cost scale, and what dominates the cost."""
    out = []
    for config in convergence.configurations(spec):
        name = label_text(config, list(spec.axes))
        mine = [r for r in rows if r["configuration"] == name and r["usable"]]
        dx = [r["dx"] for r in mine]
        error_fit = fit_power_law(dx, [r[spec.metric] for r in mine])
        particles_exp = -_exponent(dx, [r["particles"] for r in mine])
        steps_exp = -_exponent(dx, [r["steps"] for r in mine])
        cost_exp = -_exponent(dx, [r["particle_evaluations"] for r in mine])
        wall = fit_power_law([r["wall_seconds"] for r in mine], [r[spec.metric] for r in mine])
        limits = {}
        for r in mine:
            limits[r["dominant_limit"]] = limits.get(r["dominant_limit"], 0) + 1
        main_limit = max(limits, key=limits.get) if limits else "none"
        eps = sorted({round(r["evaluations_per_step"], 2) for r in mine})
        out.append({
            **config, "configuration": name, "points": len(mine), "error_order": error_fit.order,
            "cost_exponent": cost_exp,
            "error_vs_cost_slope": -error_fit.order / cost_exp if cost_exp else math.nan,
            "error_vs_wall_slope": wall.order, "error_vs_wall_stderr": wall.stderr,
            "dominant_cost": (f"particles x steps ~ dx^-{particles_exp:.2f} x dx^-{steps_exp:.2f}, "
                              f"evaluations/step {'/'.join(f'{e:g}' for e in eps)}"),
            "dominant_limit": (f"{main_limit} ({limits.get(main_limit, 0)} of {len(mine)} runs)"
                               if mine else "none"),
            "fastest_run_seconds": min((r["wall_seconds"] for r in mine), default=math.nan),
            "slowest_run_seconds": max((r["wall_seconds"] for r in mine), default=math.nan),
        })
    return out


def nice_targets(errors: list[float], count: int = 3) -> list[float]:
    """A few round error levels (1, 2, 5 x 10^k) spread over the range the runs reached."""
    errors = [e for e in errors if math.isfinite(e) and e > 0]
    if not errors:
        return []
    # Between the smallest error and the median: targets every run meets tell nothing.
    lo, hi = math.log10(min(errors)), math.log10(float(np.median(errors)))
    targets = []
    for fraction in np.linspace(0.1, 0.9, count) if hi > lo else [0.5]:
        value = 10 ** (lo + fraction * (hi - lo))
        exponent = math.floor(math.log10(value))
        mantissa = min((1, 2, 5, 10), key=lambda m: abs(math.log10(m * 10**exponent / value)))
        targets.append(float(f"{mantissa * 10**exponent:.3g}"))
    return sorted(set(targets), reverse=True)


def fastest_rows(spec: ConvergenceSpec, rows: list[dict], targets: list[float]) -> list[dict]:
    """For each target error: the configuration whose cheapest run reaching it was quickest."""
    panel = "formulation" if "formulation" in spec.axes else None
    out = []
    for target in targets:
        reached = [r for r in rows if r["usable"] and r[spec.metric] <= target]
        row = {"target_error": target}
        if not reached:
            row.update({"fastest": "not reached by any run", "resolution": "", spec.metric: math.nan,
                        "wall_seconds": math.nan, "particle_evaluations": math.nan,
                        "fewest_particle_evaluations": ""})
        else:
            best = min(reached, key=lambda r: r["wall_seconds"])
            cheapest = min(reached, key=lambda r: r["particle_evaluations"])
            row.update({"fastest": best["configuration"], "resolution": best[spec.resolution_key],
                        spec.metric: best[spec.metric], "wall_seconds": best["wall_seconds"],
                        "particle_evaluations": best["particle_evaluations"],
                        "fewest_particle_evaluations":
                            f"{cheapest['configuration']} at {cheapest[spec.resolution_key]}"})
        if panel:
            for value in spec.axes[panel]:
                mine = [r for r in reached if r[panel] == value]
                best_mine = min(mine, key=lambda r: r["wall_seconds"]) if mine else None
                row[f"best_{value}"] = (f"{best_mine['configuration']} at "
                                        f"{best_mine[spec.resolution_key]}: "
                                        f"{best_mine['wall_seconds']:.3g} s" if best_mine
                                        else "not reached")
        out.append(row)
    return out


def plot(spec: ConvergenceSpec, rows: list[dict], targets: list[float], path: Path) -> None:
    """Error against wall time and against particle-evaluations, every configuration."""
    from . import plots  # matplotlib only when drawing: --help and tables stay quick

    fig, axes = plots.plt.subplots(1, 2, figsize=(11.5, 4.6), sharey=True, constrained_layout=True)
    configs = convergence.configurations(spec)
    others = [k for k in spec.axes if k != "formulation"]
    other_values = sorted({label_text(c, others) for c in configs})
    for k, config in enumerate(configs):
        name = label_text(config, list(spec.axes))
        mine = sorted((r for r in rows if r["configuration"] == name and r["usable"]),
                      key=lambda r: r["particle_evaluations"])
        if not mine:
            continue
        colour = (plots.formulation_style(config["formulation"]).colour
                  if "formulation" in config else f"C{k % 10}")
        style = plots.LINESTYLES[other_values.index(label_text(config, others)) % len(plots.LINESTYLES)]
        for ax, x_key in zip(axes, ("wall_seconds", "particle_evaluations")):
            xs = [r[x_key] for r in mine]
            ys = [r[spec.metric] for r in mine]
            ax.loglog(xs, ys, linestyle=style, color=colour, linewidth=1.2, label=name)
            for r, x, y in zip(mine, xs, ys):
                ax.loglog([x], [y], marker=plots.LIMIT_MARKERS.get(r["dominant_limit"], "x"),
                          color=colour, linestyle="none", markersize=5)
    for ax, label in zip(axes, ("wall seconds (one thread per run)",
                                "particles x right-hand-side evaluations")):
        for target in targets:
            ax.axhline(target, color="grey", linestyle=":", linewidth=0.8)
        ax.set_xlabel(label)
        ax.grid(True, which="both", alpha=0.3)
        plots.label_log_axes(ax)
    axes[0].set_ylabel(spec.metric)
    handles, labels = axes[0].get_legend_handles_labels()
    used = {r["dominant_limit"] for r in rows if r["usable"]}
    for limit, marker in plots.LIMIT_MARKERS.items():
        if limit in used:
            handles.append(plots.plt.Line2D([], [], color="black", marker=marker, linestyle="none"))
            labels.append(f"step limited by: {limit}")
    axes[1].legend(handles, labels, fontsize=7, loc="best")
    fig.suptitle(f"{spec.scene}: work-precision ({spec.metric}); lower-left is better; "
                 f"dotted: target errors", fontsize=10)
    plots.save(fig, path)


def main(argv=None) -> int:
    parser = study_parser(STUDY, __doc__)
    add_common_arguments(parser, STUDY, "convergence")
    parser.add_argument("--from", dest="source", type=Path, default=Path("results/convergence"),
                        help="the convergence study's output folder whose case store to use "
                             "(default results/convergence)")
    parser.add_argument("--targets", type=positive_number, nargs="+", default=None,
                        help="target errors for 'fastest to reach E' (default: the spec's, "
                             "else three round values within the range reached)")
    args = parser.parse_args(argv)
    user_sets = parse_sets(args.set)
    options = run_options(args)
    for spec in selected_specs("convergence", args):
        out_dir = args.out / spec.name
        command = command_line(STUDY, spec, args, Path("results") / STUDY)
        if not scene_or_skip(spec, out_dir, STUDY, command):
            continue
        runs_dir = args.source / spec.name / "runs"
        results = convergence.run(spec, runs_dir, user_sets, options)
        convergence.check_metric(spec, results)
        rows = run_rows(spec, results)
        targets = args.targets or spec.targets or nice_targets(
            [r[spec.metric] for r in rows if r["usable"]])
        config_rows = configuration_rows(spec, rows)
        fast = fastest_rows(spec, rows, targets)
        axis_keys = list(spec.axes) or ["configuration"]
        config_columns = [*axis_keys, "points", "error_order", "cost_exponent",
                          "error_vs_cost_slope", "error_vs_wall_slope", "dominant_cost",
                          "dominant_limit", "fastest_run_seconds", "slowest_run_seconds"]
        fast_columns = ["target_error", "fastest", "resolution", spec.metric, "wall_seconds",
                        "particle_evaluations", "fewest_particle_evaluations",
                        *[k for k in (fast[0] if fast else {}) if k.startswith("best_")]]
        run_columns = [*axis_keys, spec.resolution_key, "status", spec.metric, "wall_seconds",
                       "particles", "steps", "evaluations_per_step", "particle_evaluations",
                       "pair_interactions", "dominant_limit", "limit_share", "run"]
        write_tables(config_rows, config_columns, out_dir, "work_precision")
        write_tables(fast, fast_columns, out_dir, "fastest")
        write_tables(rows, run_columns, out_dir, "work_precision_runs")
        plot(spec, rows, targets, out_dir / "work_precision.png")
        write_manifest(out_dir, {
            "study": STUDY, "spec": spec.name, "scene": spec.scene, "status": "done",
            "command": command, "spec_source": spec.source, "description": spec.description,
            "metric": spec.metric, "runs": relative(runs_dir), "targets": targets,
            "cases": len(results),
            "tables": [{"title": "Fastest configuration to reach a target error", "file": "fastest.md"},
                       {"title": "Cost and error scaling per configuration", "file": "work_precision.md"},
                       {"title": "Every run", "file": "work_precision_runs.md"}],
            "figures": [{"title": f"work-precision diagram ({spec.metric})",
                         "file": "work_precision.png"}]})
        print(f"\n{STUDY} {spec.name}: fastest configuration to reach {spec.metric} <= E")
        print(plain(fast, fast_columns[:7]), end="")
        print(f"tables: {out_dir}/fastest.md, work_precision.md; figure: "
              f"{out_dir}/work_precision.png", file=sys.stderr)
    return 0

