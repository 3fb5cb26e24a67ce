"""Numerical surface tension sigma_num of every formulation, and the physical models.

    /usr/bin/python3 -m studies surface-tension [--spec drop --spec square --spec waves]
        [--out results/surface-tension] [...the common options]

drop (studies/specs/surface_tension/drop.toml): static_drop with sigma = 0,
sigma_num = dp R (dp the time-averaged pressure jump over the last half of the
run), per formulation, density ratio, resolution R/dx and background pressure
(Monaghan's spurious interface force is proportional to the absolute
pressure); and sigma = 1 with both models (dp against sigma/R).

waves (waves.toml): interfacial_wave with sigma = 0 at two wavelengths and two
particle spacings; sigma_num is the sigma for which the capillary-gravity relation
omega^2 = [g k (rho1 - rho2) + sigma k^3] / (rho1 coth k h1 + rho2 coth k h2)
gives the measured omega; and one run with sigma > 0 (CSF).

square (square.toml): square_drop with sigma = 0 and 1, every formulation
(deformation over time).

Writes drop, square and waves .{csv,json,md} under <out>/<spec>/ and prints them.
docs/verification/numerical_surface_tension.md reads these tables.
"""

from __future__ import annotations

from . import sweep

STUDY = "surface-tension"
DROP_COLUMNS = ["formulation", "density_ratio", "resolution", "background_pressure", "surface_tension",
                "model", "status", "pressure_jump", "pressure_jump_std", "laplace_jump",
                "sigma_numerical", "pressure_jump_error", "max_speed_mean", "deformation_final",
                "wall_seconds"]
SQUARE_COLUMNS = ["formulation", "density_ratio", "resolution", "surface_tension", "status",
                  "deformation_initial", "deformation_final", "deformation_min", "relaxation_time",
                  "pressure_jump", "laplace_jump", "max_speed_mean", "wall_seconds"]
WAVE_COLUMNS = ["formulation", "wavelength", "dx", "surface_tension", "status", "omega_theory",
                "omega_measured", "omega_error", "sigma_numerical", "damping_per_period",
                "fit_residual", "wall_seconds"]


def rows_of(ctx: sweep.Context, columns: list[str]) -> list[dict]:
    rows = []
    for res in ctx.results:
        row = sweep.row(res, columns)
        # The model only matters with a surface tension to model.
        row["model"] = ctx.value(res, "surface_tension_model") if row.get("surface_tension") else "-"
        rows.append(row)
    return rows


def drop(ctx: sweep.Context) -> None:
    rows = rows_of(ctx, DROP_COLUMNS)
    ctx.table(rows, DROP_COLUMNS, "drop", "Static drop: pressure jump and sigma_num")
    sweep.show(rows, DROP_COLUMNS)


def square(ctx: sweep.Context) -> None:
    """Deformation of the square drops over time, one line per run."""
    from .plots import formulation_style, plt

    rows = rows_of(ctx, SQUARE_COLUMNS)
    ctx.table(rows, SQUARE_COLUMNS, "square", "Square drop: deformation")
    sweep.show(rows, SQUARE_COLUMNS)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for res in ctx.results:
        d = res.diagnostics()
        f, sigma = res.case.label["formulation"], ctx.value(res, "surface_tension")
        ax.plot(d["t_star"], d["deformation"], label=f"{f}, sigma = {sigma:g}",
                color=formulation_style(f).colour, linestyle="-" if sigma else "--")
    ax.axhline(1.0, color="grey", linewidth=0.5)
    ax.set_xlabel("t (capillary time at sigma = 1)")
    ax.set_ylabel("perimeter / perimeter of equal-area circle")
    ax.set_title("square_drop, ratio 0.5, 10 particles per half side")
    ax.legend(fontsize=8)
    fig.tight_layout()
    ctx.figure(fig, "square_deformation.png", "square drop: deformation over time", dpi=120)


def waves(ctx: sweep.Context) -> None:
    rows = rows_of(ctx, WAVE_COLUMNS)
    ctx.table(rows, WAVE_COLUMNS, "waves", "Interfacial waves: sigma_num from the frequency")
    sweep.show(rows, WAVE_COLUMNS)


ANALYSES = {"drop": drop, "square": square, "waves": waves}


def main(argv=None) -> int:
    return sweep.main(STUDY, __doc__, ANALYSES, argv)
