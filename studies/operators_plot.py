"""Log-log plots of operator error against h, from `sph verify --case operators`.

    build/release/solver/app/sph verify --suite full --case operators --out results/verify
    /usr/bin/python3 -m studies operators-plot --csv results/verify/operators/operators.csv \
        --out docs/verification

Writes operators_error_vs_h.png (trigonometric field, regular lattice, straight interface:
interface L2 error of every formulation in the CSV at density ratios 1, 0.1, 0.001, both
refinement paths) and, when the CSV holds perturbed sets, operators_perturbed.png (h/dx
growing, ratio 0.001, by perturbation).

It runs no cases (`sph verify` computes the operators on frozen particle sets),
so it has no --spec, --jobs or --set: only the CSV to read and where to write.
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter  # noqa: E402

from .common import prepare_out, study_parser  # noqa: E402
from .errors import InputError  # noqa: E402
from .plots import formulation_style, save  # noqa: E402

OPERATORS = ["divergence", "gradient", "pressure_gradient", "pressure_gradient_background", "laplacian"]
TITLES = {
    "divergence": "divergence (eq. 6 / 10)",
    "gradient": "gradient (eq. 6 / 10 form)",
    "pressure_gradient": "pressure gradient (eq. 8 / 11)",
    "pressure_gradient_background": "... + background p",
    "laplacian": "viscous Laplacian (Morris)",
}
RATIO_COLOURS = {1.0: "tab:blue", 0.1: "tab:orange", 0.001: "tab:red"}
# Decreasing marker sizes, hollow: curves that coincide (eq. 10/11 at every ratio) stay visible.
RATIO_MARKER_SIZE = {1.0: 8, 0.1: 5.5, 0.001: 3}
COLUMNS = ("refinement", "perturbation", "interface", "field", "operator", "formulation", "region",
           "density_ratio", "h", "l2")


def styles(rows: list[dict]) -> dict:
    """(line style, marker, short label) per formulation, in the order of the CSV."""
    names = list(dict.fromkeys(r["formulation"] for r in rows))
    out = {}
    for name in names:
        style = formulation_style(name)
        out[name] = (style.linestyle, style.marker, style.label.split(" (")[0])
    return out


def h_axis(ax) -> None:
    """Plain-number ticks on h: its range is about one decade."""
    ax.xaxis.set_major_locator(FixedLocator([0.005, 0.01, 0.02, 0.03, 0.05, 0.07]))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())


def read(path: Path) -> list[dict]:
    """The rows of operators.csv, numbers as floats; a file that is not one is InputError."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"--csv {path}: cannot read it ({getattr(e, 'strerror', None) or e})") from None
    missing = [c for c in COLUMNS if rows and c not in rows[0]]
    if not rows or missing:
        raise InputError(f"--csv {path}: expected the operators.csv of `sph verify --case operators`"
                         f"{'; missing columns ' + ', '.join(missing) if missing else ' (it is empty)'}")
    for k, r in enumerate(rows):
        for key in ("dx", "h", "perturbation", "density_ratio", "l2", "max", "rounding", "exact_l2"):
            try:
                r[key] = float(r[key])
            except (KeyError, TypeError, ValueError):
                if key in COLUMNS:
                    raise InputError(f"--csv {path}: row {k + 2}: '{key}' is not a number") from None
    return rows


def series(rows, **match):
    pts = sorted((r["h"], r["l2"]) for r in rows if all(r[k] == v for k, v in match.items()))
    return [p[0] for p in pts], [p[1] for p in pts]


def error_vs_h(rows: list[dict], out: Path) -> None:
    paths = [p for p in ("fixed", "growing") if any(r["refinement"] == p for r in rows)]
    fig, axes = plt.subplots(len(paths), len(OPERATORS), figsize=(3.2 * len(OPERATORS), 3.0 * len(paths)),
                             squeeze=False)
    for row_index, path in enumerate(paths):
        for col, op in enumerate(OPERATORS):
            ax = axes[row_index][col]
            for ratio, colour in RATIO_COLOURS.items():
                for formulation, (ls, marker, label) in styles(rows).items():
                    h, e = series(rows, refinement=path, perturbation=0.0, interface="straight",
                                  field="trigonometric", operator=op, formulation=formulation,
                                  region="interface", density_ratio=ratio)
                    if h:
                        ax.loglog(h, e, ls=ls, marker=marker, ms=RATIO_MARKER_SIZE[ratio], mfc="none",
                                  color=colour, label=f"{label}, ratio {ratio:g}")
            h, e = series(rows, refinement=path, perturbation=0.0, interface="straight", field="trigonometric",
                          operator=op, formulation="colagrossi_landrini", region="bulk", density_ratio=1.0)
            if h:
                ax.loglog(h, e, ls=":", color="grey", label="bulk")
                # reference slope 2 through the coarsest bulk point
                ax.loglog(h, [e[-1] * (x / h[-1]) ** 2 for x in h], ls="-", lw=0.6, color="black",
                          label="slope 2")
            ax.set_title(TITLES[op], fontsize=9)
            ax.grid(True, which="both", lw=0.3)
            h_axis(ax)
            if row_index == len(paths) - 1:
                ax.set_xlabel("h")
            if col == 0:
                ax.set_ylabel(f"interface L2 error\n({'h/dx = 1.4' if path == 'fixed' else 'h ~ dx^0.5'})")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle("Operators on sin(kx+0.3) cos(ky+0.7), regular lattice, straight interface (Wendland C2)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.1, 1, 0.96))
    save(fig, out / "operators_error_vs_h.png", dpi=110)


def perturbed(rows: list[dict], out: Path) -> None:
    perturbations = sorted({r["perturbation"] for r in rows})
    if len(perturbations) < 2:
        return
    fig, axes = plt.subplots(1, len(OPERATORS), figsize=(3.2 * len(OPERATORS), 3.2), squeeze=False)
    colours = plt.cm.viridis([i / max(1, len(perturbations) - 1) for i in range(len(perturbations))])
    for col, op in enumerate(OPERATORS):
        ax = axes[0][col]
        for a, colour in zip(perturbations, colours):
            for formulation, (ls, marker, label) in styles(rows).items():
                h, e = series(rows, refinement="growing", perturbation=a, interface="straight",
                              field="trigonometric", operator=op, formulation=formulation,
                              region="interface", density_ratio=0.001)
                if h:
                    ax.loglog(h, e, ls=ls, marker=marker, ms=3, color=colour,
                              label=f"{label}, a = {a:g} dx")
        ax.set_title(TITLES[op], fontsize=9)
        ax.set_xlabel("h")
        h_axis(ax)
        ax.grid(True, which="both", lw=0.3)
    axes[0][0].set_ylabel("interface L2 error (h ~ dx^0.5)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle("Perturbed lattices, density ratio 0.001, trigonometric field", fontsize=10)
    fig.tight_layout(rect=(0, 0.16, 1, 0.95))
    save(fig, out / "operators_perturbed.png", dpi=110)


def main(argv=None) -> int:
    parser = study_parser("operators-plot", __doc__)
    parser.add_argument("--csv", type=Path, default=Path("results/verify/operators/operators.csv"),
                        help="operators.csv of `sph verify --case operators` "
                             "(default results/verify/operators/operators.csv)")
    parser.add_argument("--out", type=Path, default=Path("docs/verification"),
                        help="folder of the figures (default docs/verification)")
    args = parser.parse_args(argv)
    rows = read(args.csv)
    prepare_out(args.out)
    error_vs_h(rows, args.out)
    perturbed(rows, args.out)
    return 0
