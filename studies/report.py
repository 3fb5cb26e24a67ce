"""Report: the latest study results, collected into one Markdown page.

    /usr/bin/python3 -m studies report [--results results] [--out docs/verification/report.md]

Reads every `<results>/<study>/<spec>/study.json` that a study wrote (done or
skipped), embeds its Markdown tables and copies its figures next to the report
(`<out folder>/figures/studies/`), each with the command that regenerates it.
Nothing is run: run the studies first, then this.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import shutil
from pathlib import Path

from .common import PYTHON, relative
from .tables import write_atomically

#: Sections in this order; studies not listed come after them, by name.
ORDER = ["convergence", "work-precision", "stability"]
TITLES = {"convergence": "Convergence", "work-precision": "Work–precision",
          "stability": "Stability"}
DETAIL_TABLES = ("convergence_runs.md", "work_precision_runs.md")
INTRO = {
    "convergence": "Observed order p of the error against particle spacing, from a least-squares "
                   "fit of log(error) on log(dx); ± is the standard error of the slope, `points` the "
                   "runs in the fit (runs that did not complete are listed under `excluded`).",
    "work-precision": "Error against cost for every configuration of the convergence study. "
                      "Lower-left is better; `fastest` is the configuration whose cheapest run "
                      "reaching the target error took the least wall time. Wall times are of "
                      "single-threaded runs sharing the machine, so compare them within one study.",
    "stability": "Verdict of each run (summary.json `status`) and the t_star it reached; heat-map "
                 "colour is t_star reached / t_end, green = the run completed. The stability monitor "
                 "judges each particle against its own phase: unstable when its speed exceeds "
                 "`monitor.max_mach` (1) times its phase's reference sound speed c0, or |rho/rho0 - 1| "
                 "with its phase's rho0 exceeds `monitor.max_density_deviation` (0.2), or a value is "
                 "not finite, or it is more than `monitor.max_wall_penetration` (0.5 dx) beyond a wall "
                 "(solver/core/include/sph/stability_monitor.hpp); `reason` names the bound.",
}


def manifests(results: Path) -> list[tuple[Path, dict]]:
    found = []
    for path in sorted(Path(results).glob("*/*/study.json")):
        try:
            found.append((path.parent, json.loads(path.read_text())))
        except json.JSONDecodeError:
            continue  # a study being written; its manifest lands atomically next time
    rank = {s: k for k, s in enumerate(ORDER)}
    found.sort(key=lambda item: (rank.get(item[1].get("study"), len(ORDER)),
                                 item[1].get("study", ""), item[1].get("spec", "")))
    return found


def _copy(source: Path, target: Path) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp{os.getpid()}")
    shutil.copyfile(source, tmp)
    os.replace(tmp, target)


def section(folder: Path, manifest: dict, figures_dir: Path, report_dir: Path,
            written: set[Path]) -> str:
    study, spec = manifest.get("study", "?"), manifest.get("spec", "?")
    regenerate = f"`{manifest.get('command', '?')}` then `{PYTHON} -m studies report`"
    lines = [f"### {spec}: {manifest.get('description', '')}".rstrip(": "), ""]
    if manifest.get("status") == "skipped":
        lines += [f"Skipped: {manifest.get('message', '')}", "",
                  f"Run it once the scene exists: {regenerate}.", ""]
        return "\n".join(lines)
    facts = [f"scene `{manifest.get('scene')}`", f"spec `{manifest.get('spec_source')}`",
             f"{manifest.get('cases', '?')} cases", f"results `{relative(folder)}` "
             f"({manifest.get('created', '?')}, source revision {manifest.get('revision', '?')}"
             + (f", `sph` SHA-256 {manifest['executable_sha256'][:12]}"
                if manifest.get("executable_sha256", "unknown") != "unknown" else "") + ")"]
    if manifest.get("runs"):
        facts.append(f"runs from `{manifest['runs']}`")
    if manifest.get("sets"):
        facts.append("fixed: " + ", ".join(f"`{k}={v}`" for k, v in manifest["sets"].items()))
    lines += ["; ".join(facts) + ".", "", f"Command: `{manifest.get('command')}`", ""]
    for axis, entry in manifest.get("scaled", {}).items():
        rule = f" (the scene derives `{entry['key']}`: {entry['scene_rule']})" if entry.get("scene_rule") else ""
        lines += [f"- `{axis}`: `{entry['key']}` = {axis} × `{entry['scale']}`, "
                  f"{entry.get('meaning', '')}{rule}."]
    if manifest.get("scaled"):
        lines.append("")
    tables = [t for t in manifest.get("tables", []) if (folder / t["file"]).exists()]
    by_stem = {Path(t["file"]).stem: t for t in tables}
    figures = [f for f in manifest.get("figures", []) if (folder / f["file"]).exists()]
    paired = {Path(f["file"]).stem for f in figures} & set(by_stem)
    # Summary tables first, then each figure with the table of the same name, then details.
    for table in tables:
        if Path(table["file"]).stem not in paired and table["file"] not in DETAIL_TABLES:
            lines += _table(folder, table)
    for figure in figures:
        target = figures_dir / f"{study}-{spec}-{figure['file']}"
        _copy(folder / figure["file"], target)
        written.add(target)
        rel = os.path.relpath(target, report_dir)
        lines += [f"![{figure['title']}]({rel})", "",
                  f"*{figure['title']}. Regenerate: {regenerate}.*", ""]
        stem = Path(figure["file"]).stem
        if stem in paired:
            lines += _table(folder, by_stem[stem])
    for table in tables:
        if table["file"] in DETAIL_TABLES:
            body = (folder / table["file"]).read_text().rstrip()
            lines += [f"<details><summary>{table['title']}</summary>", "", body, "", "</details>", ""]
    return "\n".join(lines)


def _table(folder: Path, table: dict) -> list[str]:
    return [f"**{table['title']}**", "", (folder / table["file"]).read_text().rstrip(), ""]


def build(results: Path, out: Path) -> str:
    report_dir = out.parent
    figures_dir = report_dir / "figures" / "studies"
    written: set[Path] = set()
    found = manifests(results)
    date = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    lines = ["# Verification report: studies", "",
             f"Generated by `{PYTHON} -m studies report` on {date} from `{relative(results)}`. "
             f"Every section names the command that "
             f"regenerates it; [docs/studies.md](../studies.md) explains the studies, their "
             f"columns and how to read the plots.", ""]
    if not found:
        lines += [f"No study results under `{relative(results)}` yet: run e.g. "
                  f"`{PYTHON} -m studies convergence`, then this report.", ""]
    current = None
    for folder, manifest in found:
        study = manifest.get("study", "?")
        if study != current:
            current = study
            lines += [f"## {TITLES.get(study, study)}", ""]
            if study in INTRO:
                lines += [INTRO[study], ""]
        lines.append(section(folder, manifest, figures_dir, report_dir, written))
    if figures_dir.exists():  # figures of studies no longer in the results
        for stale in figures_dir.glob("*.png"):
            if stale not in written:
                stale.unlink()
    return "\n".join(lines).rstrip() + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m studies report", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=Path("results"),
                        help="folder holding <study>/<spec>/study.json (default results)")
    parser.add_argument("--out", type=Path, default=Path("docs/verification/report.md"),
                        help="the report (default docs/verification/report.md); figures go to "
                             "figures/studies/ next to it")
    args = parser.parse_args(argv)
    text = build(args.results, args.out)
    write_atomically(args.out, text)
    print(f"report: {args.out} ({len(manifests(args.results))} study results)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
