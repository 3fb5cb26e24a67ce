"""The seed paper's rising bubble: its figures and the density-ratio stability table.

    /usr/bin/python3 -m studies rising-bubble --spec figures   [--set resolution=16]
    /usr/bin/python3 -m studies rising-bubble --spec stability [--axis resolution=10,20]
        [--axis density_ratio=0.5,0.1,0.001] [--out results/rising-bubble] [...the common options]

`figures` (studies/specs/rising_bubble/figures.toml) runs every formulation at
density ratios 0.5, 0.1 and 0.001 with frames at the paper's times and draws:
fig2 (ratio 0.5, t* = 4.427), fig3 (ratio 0.1, t* = 0.127, the paper's time,
and the last frame every formulation reached), fig4 (ratio 0.001, at t* =
6.325 side by side, and the eight times of the paper for each formulation),
the formulations side by side, and the probes over time. `stability`
(stability.toml) runs formulation x ratio x resolution and writes
stability.json/.csv/.md: one row per run with the verdict of the stability
monitor and the probes' figures.
"""

from __future__ import annotations

from . import sweep
from .runner import Result

STUDY = "rising-bubble"
PAPER_TIMES = [1.897, 2.530, 3.162, 3.795, 4.427, 5.060, 5.692, 6.325]
PAPER_RATIOS = (0.5, 0.1, 0.001)

STABILITY_COLUMNS = [
    "formulation", "density_ratio", "resolution", "status", "t_star_reached", "reason",
    "wall_seconds", "steps", "centroid_rise", "interface_on_axis_max", "roughness_mean",
    "roughness_max", "stray_particles_max", "max_density_deviation_heavy",
    "max_density_deviation_light", "kinetic_energy_max",
]


def stability_row(res: Result) -> dict:
    row = sweep.row(res, STABILITY_COLUMNS)
    if res.status in ("rejected", "crashed"):
        return row
    d = res.diagnostics()
    for phase in ("heavy", "light"):
        row[f"max_density_deviation_{phase}"] = float(d[f"max_density_deviation_{phase}"].max())
    row["kinetic_energy_max"] = float(d["kinetic_energy"].max())
    return row


def stability(ctx: sweep.Context) -> None:
    rows = [stability_row(r) for r in ctx.results]
    ctx.table(rows, STABILITY_COLUMNS, "stability",
              "Rising bubble: stability verdict and probes per formulation, ratio, resolution")
    sweep.show(rows, STABILITY_COLUMNS[:8])


def figures(ctx: sweep.Context) -> None:
    from .frames import draw_particles, nearest_frame
    from .plots import formulation_style, plt

    formulations = ctx.formulations
    runs = {(f, ratio): ctx.one(formulation=f, density_ratio=ratio)
            for ratio in PAPER_RATIOS for f in formulations}
    n = ctx.value(runs[(formulations[0], PAPER_RATIOS[0])], "resolution")
    dx = 1.0 / n
    view = dict(xlim=(0, 3), ylim=(0, 8))
    width = 3.5 * len(formulations)

    def side_by_side(ratio, t_star, name, title):
        fig, axes = plt.subplots(1, len(formulations), figsize=(width, 9.5), squeeze=False)
        for ax, f in zip(axes[0], formulations):
            res = runs[(f, ratio)]
            t, frame = nearest_frame(res.directory, t_star)
            draw_particles(ax, frame, dx, **view)
            status = "" if res.summary["status"] == "completed" else \
                f"\n{res.summary['status']} at t* = {res.summary['t_end_reached']:.3f}"
            ax.set_title(f"{formulation_style(f).label}\nt* = {t:.3f}{status}", fontsize=9)
        fig.suptitle(f"density ratio {ratio}, R/dx = {n}", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, name, title)

    side_by_side(0.5, 4.427, "fig2_ratio0.5_t4.427.png", "density ratio 0.5 at t* = 4.427 (Fig. 2)")
    side_by_side(0.1, 0.127, "fig3_ratio0.1_t0.127.png", "density ratio 0.1 at t* = 0.127 (Fig. 3)")
    last = min(min(6.325, runs[(f, 0.1)].summary["t_end_reached"]) for f in formulations)
    side_by_side(0.1, last, "fig3_ratio0.1_last.png",
                 "density ratio 0.1 at the last time every formulation reached")
    side_by_side(0.001, 6.325, "fig4_ratio0.001_both_t6.325.png", "density ratio 0.001 at t* = 6.325")

    for f in formulations:
        fig, axes = plt.subplots(2, 4, figsize=(12, 13))
        res = runs[(f, 0.001)]
        for ax, t_star in zip(axes.ravel(), PAPER_TIMES):
            t, frame = nearest_frame(res.directory, t_star)
            draw_particles(ax, frame, dx, **view)
            ax.set_title(f"t* = {t:.3f}", fontsize=9)
        fig.suptitle(f"{formulation_style(f).label}, density ratio 0.001, R/dx = {n} "
                     f"(the times of the paper's Fig. 4)", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, f"fig4_ratio0.001_{f}.png", f"{f}, density ratio 0.001, the paper's times",
                   dpi=90)

    probes = [("y_centroid", "bubble centroid height / R"), ("interface_on_axis", "interface on the axis / R"),
              ("roughness", "interface roughness / dx"), ("stray_particles", "stray particles"),
              ("kinetic_energy", "kinetic energy")]
    fig, axes = plt.subplots(len(probes), len(PAPER_RATIOS), figsize=(12, 13), sharex=True)
    for col, ratio in enumerate(PAPER_RATIOS):
        for f in formulations:
            style = formulation_style(f)
            d = runs[(f, ratio)].diagnostics()
            for row, (key, title) in enumerate(probes):
                axes[row, col].plot(d["t_star"], d[key], linestyle=style.linestyle,
                                    color=style.colour, label=style.label)
                axes[row, col].set_ylabel(title, fontsize=8)
        axes[0, col].set_title(f"density ratio {ratio}")
        axes[-1, col].set_xlabel("t* = t sqrt(g/R)")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    ctx.figure(fig, "probes.png", "probes over time", dpi=80)
    rows = [stability_row(r) for r in ctx.results]
    ctx.table(rows, STABILITY_COLUMNS, "figures_runs", "The runs of the figures")


ANALYSES = {"figures": figures, "stability": stability}


def main(argv=None) -> int:
    return sweep.main(STUDY, __doc__, ANALYSES, argv)
