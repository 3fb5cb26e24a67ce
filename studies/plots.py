"""Figures of the studies: matplotlib with the Agg backend, written atomically as PNG."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display on CI machines; must precede pyplot
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

#: Colours, markers and line styles of the formulations, by their index in `sph list --json`.
PALETTE = ["tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple", "tab:brown",
           "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]
#: Nicer names of the seed paper's two formulations; any other is shown by its name.
FORMULATION_LABELS = {"monaghan": "Monaghan (eqs. 6, 8)",
                      "colagrossi_landrini": "Colagrossi-Landrini (eqs. 10, 11)"}
LINESTYLES = ["-", "--", ":", "-."]
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]
#: Marker of the time-step limit that bounded most steps (work-precision).
LIMIT_MARKERS = {"acoustic": "o", "force": "^", "viscous": "s", "none": "x"}


@dataclass(frozen=True)
class Style:
    colour: str
    marker: str
    linestyle: str
    label: str


def formulation_style(name: str) -> Style:
    """One formulation's colour, marker, line style and label, the same in every figure.

    Fixed by the formulation's index in the solver's registry, so a formulation
    added to `sph` gets the next colour without any change here.
    """
    names = _registered()
    k = names.index(name) if name in names else len(names) + sum(map(ord, name)) % len(PALETTE)
    return Style(PALETTE[k % len(PALETTE)], MARKERS[k % len(MARKERS)],
                 LINESTYLES[k % len(LINESTYLES)], FORMULATION_LABELS.get(name, name))


def _registered() -> list[str]:
    try:
        from .scenes import formulation_names

        return formulation_names()
    except (SystemExit, OSError):  # no sph at hand (plotting stored tables): by name only
        return []


def save(fig, path: Path, dpi: int = 120) -> None:
    """Saves a figure as PNG via a temporary file, so a reader never sees half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}.png")
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def label_log_axes(ax) -> None:
    """Labels the 2 and 5 minor ticks of log axes, so a decade-wide plot can be read."""
    from matplotlib.ticker import LogFormatterSciNotation

    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() == "log":
            axis.set_minor_formatter(LogFormatterSciNotation(labelOnlyBase=False,
                                                             minor_thresholds=(2, 0.5)))
            axis.set_tick_params(which="minor", labelsize=7)


def status_heatmap(panels: list[tuple[str, np.ndarray, list[list[str]]]], x_label: str,
                   x_ticks: list, y_label: str, y_ticks: list, title: str, path: Path) -> None:
    """One heat map per panel: colour = fraction of t_end reached, cells annotated.

    `panels` holds (panel title, fraction[y, x], cell text[y][x]); nan cells
    (no result) are grey.
    """
    n = len(panels)
    width = max(3.2, 0.85 * len(x_ticks) + 1.4)
    height = max(2.6, 0.7 * len(y_ticks) + 1.6)
    fig, axes = plt.subplots(1, n, figsize=(width * n + 0.8, height), squeeze=False,
                             sharey=True, constrained_layout=True)
    cmap = matplotlib.colormaps["RdYlGn"].copy()
    cmap.set_bad("lightgrey")
    image = None
    for ax, (panel_title, fraction, text) in zip(axes[0], panels):
        image = ax.imshow(np.ma.masked_invalid(fraction), cmap=cmap, vmin=0.0, vmax=1.0,
                          aspect="auto", origin="lower")
        for iy in range(fraction.shape[0]):
            for ix in range(fraction.shape[1]):
                ax.text(ix, iy, text[iy][ix], ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(x_ticks)), [_tick(v) for v in x_ticks], fontsize=8)
        ax.set_yticks(range(len(y_ticks)), [_tick(v) for v in y_ticks], fontsize=8)
        ax.set_xlabel(x_label)
        ax.set_title(panel_title, fontsize=9)
    axes[0][0].set_ylabel(y_label)
    fig.colorbar(image, ax=axes[0].tolist(), label="t_star reached / t_end", shrink=0.9)
    fig.suptitle(title, fontsize=10)
    save(fig, path)


def _tick(value) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)
