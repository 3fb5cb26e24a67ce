"""Viscosity: the Hysing et al. (2009) benchmark, and the Reynolds number of the seed paper's bubble.

    /usr/bin/python3 -m studies.viscosity hysing   [--cases 1] [--resolutions 8 12 16] [--out results/viscosity]
    /usr/bin/python3 -m studies.viscosity reynolds [--resolution 10] [--ratio 0.1]
                     [--reynolds 100 1000 10000 inf] [--out results/viscosity]

`hysing` runs hysing_bubble (both formulations x resolutions x test cases) and
writes hysing_case<N>.md/.csv/.json (the benchmark's figures, their relative errors
against MooNMD, wall time per run) and, per test case, the centroid, rise
velocity and circularity against time next to the reference curves, and the
bubble at t = 3 against MooNMD's interface. `reynolds` runs rising_bubble with
laminar viscosity at Re = sqrt(g (2R)^3)/nu_heavy and inviscid, both
formulations: reynolds.md (.csv, .json), the probes side by side and snapshots.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from .runner import Case, Result, run_cases
from .tables import plain, write_tables

ROOT = Path(__file__).resolve().parent.parent


def reference_dir() -> Path:
    """../shared/reference next to the checkout (or a worktree two levels down), or $SPH_REFERENCE."""
    import os

    if os.environ.get("SPH_REFERENCE"):
        return Path(os.environ["SPH_REFERENCE"])
    for base in (ROOT.parent, ROOT.parent.parent):
        if (base / "shared" / "reference").is_dir():
            return base / "shared" / "reference"
    raise SystemExit("reference data not found: set SPH_REFERENCE to the folder of hysing2009_*.csv")


FORMULATIONS = ["monaghan", "colagrossi_landrini"]
LABEL = {"monaghan": "Monaghan", "colagrossi_landrini": "Colagrossi-Landrini"}
FIGURES = ["rise_velocity_max", "t_rise_velocity_max", "circularity_min", "t_circularity_min", "y_centroid_t3"]

HYSING_COLUMNS = ["test_case", "formulation", "resolution", "status", "particles", "steps", "wall_seconds",
                  *[c for f in FIGURES for c in (f, f"{f}_relative_error")], "bubble_area_change"]
REYNOLDS_COLUMNS = ["formulation", "reynolds", "status", "t_star_reached", "reason", "wall_seconds", "steps",
                    "centroid_rise", "interface_on_axis_max", "roughness_mean", "interface_gap_mean",
                    "stray_particles_max", "kinetic_energy_final"]


def parse_sets(items: list[str]) -> dict:
    return dict(s.split("=", 1) for s in items)


def read_reference_csv(path: Path) -> list[dict]:
    """A reference CSV (leading '#' lines are its provenance) as a list of rows."""
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    names = lines[0].split(",")
    rows = []
    for line in lines[1:]:
        row = {}
        for name, value in zip(names, line.split(",")):
            try:
                row[name] = float(value)
            except ValueError:
                row[name] = value
        rows.append(row)
    return rows


def moonmd_series(test_case: int) -> dict:
    import numpy as np

    rows = read_reference_csv(reference_dir() / f"hysing2009_case{test_case}_MooNMD_timeseries.csv")
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def hysing(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from .frames import nearest_frame

    out = Path(args.out)
    extra = parse_sets(args.set)
    cases = [Case("hysing_bubble", {"test_case": tc, "formulation": f, "resolution": n,
                                    "output.frame_interval": 3.0, **extra},
                  label={"test_case": tc, "formulation": f, "resolution": n})
             for tc in args.cases for n in args.resolutions for f in FORMULATIONS]
    results = run_cases(cases, out / "runs_hysing", jobs=args.jobs, runs_dir=out / "runs")
    rows = []
    for res in results:
        s = res.summary
        row = {**res.case.label, "status": s["status"], "particles": s.get("particles"),
               "steps": s.get("steps"), "wall_seconds": s.get("wall_seconds")}
        row.update({k: res.metrics.get(k, float("nan")) for k in HYSING_COLUMNS if k in res.metrics})
        rows.append(row)
    for tc in args.cases:
        write_tables([r for r in rows if r["test_case"] == tc], HYSING_COLUMNS, out, f"hysing_case{tc}")
    print(plain(rows, ["test_case", "formulation", "resolution", "status", "wall_seconds", "rise_velocity_max",
                       "circularity_min", "y_centroid_t3", "y_centroid_t3_relative_error"]), end="")

    sampled = read_reference_csv(reference_dir() / "hysing2009_sampled_curves_lethe.csv")
    probes = [("y_centroid", "centroid height y_c"), ("rise_velocity", "rise velocity u_c"),
              ("circularity", "circularity")]
    for tc in args.cases:
        ref = moonmd_series(tc)
        fig, axes = plt.subplots(2, 3, figsize=(14, 8), sharex=True)
        for row_axes, f in zip(axes, FORMULATIONS):
            for ax, (key, title) in zip(row_axes, probes):
                ax.plot(ref["t"], ref[key], "k-", lw=2.5, alpha=0.35, label="MooNMD (Hysing 2009)")
                pts = [r for r in sampled if r["case"] == f"c{tc}" and r["quantity"] == key]
                if pts:
                    ax.plot([r["t"] for r in pts], [r["value"] for r in pts], "ks", ms=3,
                            label=f"{pts[0]['group']} (sampled by Lethe)")
                for res in results:
                    lab = res.case.label
                    if lab["test_case"] != tc or lab["formulation"] != f:
                        continue
                    d = res.diagnostics()
                    ax.plot(d["t"], d[key], lw=1, label=f"R/dx = {lab['resolution']}"
                            + ("" if res.status == "completed" else f" ({res.status})"))
                ax.set_title(f"{LABEL[f]}: {title}", fontsize=9)
                ax.grid(alpha=0.3)
            row_axes[0].legend(fontsize=7)
        for ax in axes[-1]:
            ax.set_xlabel("t")
        fig.suptitle(f"Hysing et al. 2009, test case {tc}", fontsize=10)
        fig.tight_layout()
        fig.savefig(out / f"hysing_case{tc}_probes.png", dpi=90)
        plt.close(fig)
        print(f"wrote {out / f'hysing_case{tc}_probes.png'}")

        shape = read_reference_csv(reference_dir() / f"hysing2009_case{tc}_MooNMD_shape_t3.csv")
        fig, axes = plt.subplots(1, 2, figsize=(9, 6))
        for ax, f in zip(axes, FORMULATIONS):
            finest = max((r for r in results if r.case.label["test_case"] == tc
                          and r.case.label["formulation"] == f), key=lambda r: r.case.label["resolution"])
            t, frame = nearest_frame(finest.directory, 3.0)
            light = frame["phase"] > 0.5
            ax.plot(frame["x"][light], frame["y"][light], ".", ms=2, color="tab:blue",
                    label=f"bubble particles, R/dx = {finest.case.label['resolution']}, t = {t:.2f}")
            ax.plot([r["x"] for r in shape], [r["y"] for r in shape], "k.", ms=1, label="MooNMD interface, t = 3")
            ax.plot([1 - r["x"] for r in shape], [r["y"] for r in shape], "k.", ms=1)
            ax.set_aspect("equal")
            ax.set_xlim(0, 1)
            ax.set_ylim(0.7, 1.6)
            ax.set_title(LABEL[f], fontsize=9)
            ax.legend(fontsize=7, loc="lower center")
        fig.suptitle(f"test case {tc}: the bubble at t = 3", fontsize=10)
        fig.tight_layout()
        fig.savefig(out / f"hysing_case{tc}_shape_t3.png", dpi=90)
        plt.close(fig)
        print(f"wrote {out / f'hysing_case{tc}_shape_t3.png'}")
    print(f"tables: {out}/hysing_case<N>.md (.csv, .json)")
    return 0


def reynolds_row(res: Result) -> dict:
    s, m = res.summary, res.metrics
    row = {**res.case.label, "status": s["status"], "t_star_reached": s["t_end_reached"], "reason": s["reason"],
           "wall_seconds": s["wall_seconds"], "steps": s["steps"]}
    row.update({k: m.get(k, float("nan")) for k in REYNOLDS_COLUMNS if k in m})
    row["kinetic_energy_final"] = float(res.diagnostics()["kinetic_energy"][-1])
    return row


def reynolds(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .frames import draw_particles, nearest_frame

    out = Path(args.out)
    extra = parse_sets(args.set)
    t_end = 6.325
    # The Reynolds sweep was made, and is documented (viscosity.md), with the stabilised
    # configuration (artificial viscosity 0.02 and MLS re-initialisation on top of XSPH);
    # --set configuration=paper runs it in the paper's.
    user_extra, extra = extra, {"configuration": "stabilised", **extra}
    cases = [Case("rising_bubble", {"formulation": f, "reynolds": re, "density_ratio": args.ratio,
                                    "resolution": args.resolution, "t_end": t_end,
                                    "output.frame_interval": t_end / 2, **extra},
                  label={"formulation": f, "reynolds": re})
             for re in args.reynolds for f in FORMULATIONS]
    results = run_cases(cases, out / "runs_reynolds", jobs=args.jobs, runs_dir=out / "runs")
    rows = [reynolds_row(r) for r in results]
    stem = f"reynolds_ratio{args.ratio:g}" + "".join(f"_{k.split('.')[-1]}{v}" for k, v in user_extra.items())
    write_tables(rows, REYNOLDS_COLUMNS, out, stem)
    print(plain(rows, REYNOLDS_COLUMNS[:7]), end="")
    run = {(r.case.label["formulation"], r.case.label["reynolds"]): r for r in results}

    def re_label(re):
        return "inviscid" if math.isinf(re) else f"Re = {re:g}"

    probes = [("y_centroid", "bubble centroid / R"), ("interface_on_axis", "interface on the axis / R"),
              ("roughness", "interface roughness / dx"), ("kinetic_energy", "kinetic energy")]
    fig, axes = plt.subplots(len(probes), 2, figsize=(11, 11), sharex=True)
    for col, f in enumerate(FORMULATIONS):
        for re in args.reynolds:
            d = run[(f, re)].diagnostics()
            for row, (key, title) in enumerate(probes):
                axes[row, col].plot(d["t_star"], d[key], lw=1, label=re_label(re))
                axes[row, col].set_ylabel(title, fontsize=8)
                axes[row, col].grid(alpha=0.3)
        axes[0, col].set_title(LABEL[f])
        axes[-1, col].set_xlabel("t* = t sqrt(g/R)")
    axes[0, 0].legend(fontsize=7)
    settings = "".join(f", {k} = {v}" for k, v in extra.items())
    fig.suptitle(f"rising bubble, density ratio {args.ratio:g}, R/dx = {args.resolution}{settings}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / f"{stem}_probes.png", dpi=80)
    plt.close(fig)
    print(f"wrote {out / f'{stem}_probes.png'}")

    dx = 1.0 / args.resolution
    for t_star in (t_end / 2, t_end):
        fig, axes = plt.subplots(2, len(args.reynolds), figsize=(2.6 * len(args.reynolds), 12))
        for row, f in enumerate(FORMULATIONS):
            for col, re in enumerate(args.reynolds):
                ax = axes[row, col]
                res = run[(f, re)]
                t, frame = nearest_frame(res.directory, t_star)
                draw_particles(ax, frame, dx, xlim=(0, 3), ylim=(0, 8))
                status = "" if res.status == "completed" else f"\n{res.status} at t* = {res.summary['t_end_reached']:.3f}"
                ax.set_title(f"{LABEL[f]}\n{re_label(re)}, t* = {t:.3f}{status}", fontsize=8)
        fig.suptitle(f"rising bubble, density ratio {args.ratio:g}, R/dx = {args.resolution}{settings}", fontsize=10)
        fig.tight_layout()
        name = f"{stem}_t{t_star:.3f}.png"
        fig.savefig(out / name, dpi=80)
        plt.close(fig)
        print(f"wrote {out / name}")
    print(f"tables: {out}/{stem}.md (.csv, .json)")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("hysing", "reynolds"):
        p = sub.add_parser(name)
        p.add_argument("--out", type=Path, default=Path("results/viscosity"))
        p.add_argument("--jobs", type=int, default=2, help="runs at once, one thread each (default 2)")
        p.add_argument("--set", action="append", default=[], help="key=value for every run")
    sub.choices["hysing"].add_argument("--cases", type=int, nargs="+", default=[1])
    sub.choices["hysing"].add_argument("--resolutions", type=int, nargs="+", default=[8, 12, 16])
    sub.choices["reynolds"].add_argument("--resolution", type=int, default=10)
    sub.choices["reynolds"].add_argument("--ratio", type=float, default=0.1)
    sub.choices["reynolds"].add_argument("--reynolds", type=float, nargs="+",
                                         default=[100.0, 1000.0, 10000.0, math.inf])
    args = parser.parse_args(argv)
    return hysing(args) if args.command == "hysing" else reynolds(args)


if __name__ == "__main__":
    raise SystemExit(main())
