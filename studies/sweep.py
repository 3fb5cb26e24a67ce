"""The driver shared by the sweep studies (hydrostatic, rising-bubble, interfacial-wave, ...).

A sweep study is a set of *analyses* (functions that turn a spec's results into
tables and figures); its specs live under `studies/specs/<study>/` and each
names its analysis. The driver does the rest the same way for every study:
the common options, `--axis` and `--formulations`, the cases (through the
runner: cached, resumable, local or on a Dask cluster), the manifest
`study.json` that `python3 -m studies report` collects.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass, field
from pathlib import Path

from .common import (add_common_arguments, command_line, parse_sets, parse_value, relative,
                     run_options, scene_or_skip, selected_specs, study_parser, write_manifest)
from .errors import InputError
from .runner import Result, run_cases
from .scenes import formulation_names, resolved_parameters
from .specs import SpecError, SweepSpec
from .tables import plain, write_tables


def parse_axes(items: list[str]) -> dict:
    """`--axis key=v1,v2,...` as {key: [values]}, each value read as TOML like --set."""
    axes = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip() or not text.strip():
            raise InputError(f"--axis: expected key=value1,value2,..., got '{item}'")
        axes[key.strip()] = [parse_value(v.strip()) for v in text.split(",")]
    return axes


@dataclass
class Context:
    """One spec's results and the outputs an analysis writes for them."""

    study: str
    spec: SweepSpec
    out: Path
    results: list[Result]
    user_sets: dict
    tables: list = field(default_factory=list)  # manifest entries {"title", "file"}
    figures: list = field(default_factory=list)

    @property
    def formulations(self) -> list[str]:
        """The spec's formulations, in the solver's order."""
        present = {r.case.label["formulation"] for r in self.results}
        return [f for f in self.spec.formulations if f in present] + \
            sorted(present - set(self.spec.formulations))

    def value(self, result: Result, key: str):
        """A case's value of a scene parameter: its label, else its resolved scene."""
        if key in result.case.label:
            return result.case.label[key]
        return _resolved(result.directory).get(key)

    def find(self, **match) -> list[Result]:
        """The results whose label or resolved scene has these values."""
        return [r for r in self.results if all(self.value(r, k) == v for k, v in match.items())]

    def one(self, **match) -> Result:
        found = self.find(**match)
        if not found:
            raise InputError(f"{self.spec.where}: analysis '{self.spec.analysis}' needs a case with "
                             f"{', '.join(f'{k} = {v}' for k, v in match.items())}; the spec has none")
        return found[0]

    def table(self, rows: list[dict], columns: list[str], stem: str, title: str) -> None:
        write_tables(rows, columns, self.out, stem)
        self.tables.append({"title": title, "file": f"{stem}.md"})

    def figure(self, fig, name: str, title: str, dpi: int = 110) -> None:
        from . import plots

        plots.save(fig, self.out / name, dpi=dpi)
        self.figures.append({"title": title, "file": name})
        print(f"wrote {self.out / name}", file=sys.stderr)


@functools.lru_cache(maxsize=4096)
def _resolved(directory: Path) -> dict:
    try:
        return resolved_parameters((Path(directory) / "scene.toml").read_text())
    except (OSError, ValueError):
        return {}


SUMMARY_ALIASES = {"t_star_reached": "t_end_reached"}


def row(result: Result, columns: list[str]) -> dict:
    """A table row: each column from the case's label, summary.json, its metrics, or its scene."""
    s, m = result.summary, result.metrics
    resolved = _resolved(result.directory)
    out = {}
    for c in columns:
        if c in result.case.label:
            out[c] = result.case.label[c]
        elif SUMMARY_ALIASES.get(c, c) in s and c != "metrics":
            out[c] = s[SUMMARY_ALIASES.get(c, c)]
        elif c in m:
            out[c] = m[c]
        elif c in resolved:
            out[c] = resolved[c]
    return out


def main(study: str, doc: str, analyses: dict, argv=None) -> int:
    """The command `python3 -m studies <study>`: every selected spec, its cases, its analysis."""
    spec_dir = study.replace("-", "_")
    parser = study_parser(study, doc)
    add_common_arguments(parser, study, spec_dir)
    parser.add_argument("--axis", action="append", default=[], metavar="KEY=V1,V2,...",
                        help="new values for an axis the spec varies; repeatable")
    parser.add_argument("--formulations", nargs="+", default=None, metavar="NAME",
                        help="only these formulations (default: the spec's, else every "
                             "registered formulation)")
    args = parser.parse_args(argv)
    user_sets = parse_sets(args.set)
    axes = parse_axes(args.axis)
    options = run_options(args)
    if args.formulations:
        unknown = [f for f in args.formulations if f not in formulation_names()]
        if unknown:
            raise InputError(f"--formulations: {', '.join(unknown)} not registered in this sph; "
                             f"registered: {', '.join(formulation_names())}")
    for spec in selected_specs(spec_dir, args):
        analysis = spec.analysis or (next(iter(analyses)) if len(analyses) == 1 else None)
        if analysis not in analyses:
            raise SpecError(f"{spec.where}: 'analysis' must be one of {', '.join(analyses)}, "
                            f"got {analysis!r}")
        spec.analysis = analysis
        out_dir = args.out / spec.name
        extra = [a for item in args.axis for a in ("--axis", item)]
        if args.formulations:
            extra += ["--formulations", *args.formulations]
        command = command_line(study, spec, args, Path("results") / study, extra)
        if not scene_or_skip(spec, out_dir, study, command):
            continue
        if args.formulations:
            spec.select_formulations(args.formulations)
        if axes:
            spec.override_axes(axes)
        cases = spec.cases(user_sets)
        results = run_cases(cases, out_dir, runs_dir=out_dir / "runs", **options)
        ctx = Context(study, spec, out_dir, results, user_sets)
        analyses[analysis](ctx)
        write_manifest(out_dir, {
            "study": study, "spec": spec.name, "scene": spec.scene, "status": "done",
            "analysis": analysis, "command": command, "spec_source": spec.source,
            "description": spec.description, "formulations": ctx.formulations,
            "sets": {**spec.sets, **user_sets}, "cases": len(results),
            "tables": ctx.tables, "figures": ctx.figures})
        print(f"tables: {', '.join(relative(out_dir / t['file']) for t in ctx.tables)}",
              file=sys.stderr)
    return 0


def show(rows: list[dict], columns: list[str]) -> None:
    """Prints a table to stdout (the same rows as the .md file, fewer columns)."""
    print(plain(rows, columns), end="")

