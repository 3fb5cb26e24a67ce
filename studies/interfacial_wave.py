"""Interfacial wave: frequency against linear theory, every formulation, four density ratios.

    /usr/bin/python3 -m studies interfacial-wave [--spec frequency] [--axis resolution=20,24,28]
        [--axis density_ratio=0.5,0.1,0.01,0.001] [--set t_end=2] [--out results/interfacial-wave]
        [...the common options]

Spec studies/specs/interfacial_wave/frequency.toml: formulation x density ratio
x resolution (wavelength / dx) of the `interfacial_wave` scene. Writes into <out>/<spec>/:
  interfacial_wave.md/.csv/.json  one row per run: omega_measured, omega_theory,
                                  omega_error (relative, signed), damping, mixed
                                  fraction, wall time;
  band.md                         per formulation and ratio, the spread of
                                  omega_error over the resolutions (the band the
                                  CI tolerance is derived from);
  omega_error.png                 omega_error against resolution, per ratio.
"""

from __future__ import annotations

import math

from . import sweep
from .runner import Result

STUDY = "interfacial-wave"
COLUMNS = ["formulation", "density_ratio", "resolution", "status", "omega_theory", "omega_measured",
           "omega_error", "damping_rate", "damping_per_period", "fit_residual", "mixed_fraction",
           "steps", "wall_seconds"]


def row(res: Result) -> dict:
    r = sweep.row(res, COLUMNS)
    if res.status != "completed":
        r["status"] = f"{res.status} at t* = {res.summary.get('t_end_reached', math.nan):.3g}"
    return r


def _measured(row: dict) -> bool:
    """A completed run whose frequency fit gave a number (too short a run gives none)."""
    e = row.get("omega_error")
    return row["status"] == "completed" and isinstance(e, (int, float)) and math.isfinite(e)


def frequency(ctx: sweep.Context) -> None:
    from .plots import formulation_style, plt

    rows = [row(r) for r in ctx.results]
    ctx.table(rows, COLUMNS, "interfacial_wave", "Frequency against linear theory, every run")
    ratios = list(dict.fromkeys(r["density_ratio"] for r in rows))
    band = []
    for f in ctx.formulations:
        for ratio in ratios:
            errs = [r["omega_error"] for r in rows
                    if r["formulation"] == f and r["density_ratio"] == ratio and _measured(r)]
            band.append({"formulation": f, "density_ratio": ratio, "runs": len(errs),
                         "omega_error_min": min(errs, default=math.nan),
                         "omega_error_max": max(errs, default=math.nan),
                         "abs_max": max(map(abs, errs), default=math.nan)})
    band_columns = ["formulation", "density_ratio", "runs", "omega_error_min", "omega_error_max", "abs_max"]
    ctx.table(band, band_columns, "band", "Spread of omega_error over the resolutions")

    fig, axes = plt.subplots(1, len(ratios), figsize=(3.2 * len(ratios), 3.4), sharey=True,
                             squeeze=False)
    for ax, ratio in zip(axes[0], ratios):
        for f in ctx.formulations:
            style = formulation_style(f)
            pts = sorted((r["resolution"], r["omega_error"]) for r in rows
                         if r["formulation"] == f and r["density_ratio"] == ratio and _measured(r))
            if pts:
                ax.plot(*zip(*pts), marker=style.marker, linestyle=style.linestyle,
                        color=style.colour, label=f)
            else:
                ax.text(0.5, 0.9, f"{f}: no frequency", transform=ax.transAxes, ha="center", fontsize=7,
                        color=style.colour)
        ax.axhline(0.0, color="grey", lw=0.5)
        ax.set_title(f"density ratio {ratio}", fontsize=9)
        ax.set_xlabel("wavelength / dx")
    axes[0][0].set_ylabel("(omega - omega_theory) / omega_theory")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    ctx.figure(fig, "omega_error.png", "omega_error against resolution, per density ratio", dpi=100)

    sweep.show(rows, ["formulation", "density_ratio", "resolution", "status", "omega_error",
                      "damping_per_period", "mixed_fraction", "wall_seconds"])
    sweep.show(band, band_columns)


ANALYSES = {"frequency": frequency}


def main(argv=None) -> int:
    return sweep.main(STUDY, __doc__, ANALYSES, argv)
