"""The interface's oscillations at the scales the seed paper's Fig. 2 shows.

The paper (ratio 0.5) says Monaghan's interface "shows large oscillations":
deformations of the interface visible at the scale of the bubble, not the
particle-scale scatter that `roughness` (in dx) measures. This module measures
the oscillation of the interface between two scales:

1. the interface is the 1/2 contour of the light phase's colour field
   C(x) = sum_j V_j chi_j W(x - x_j; h_c) / sum_j V_j W(x - x_j; h_c), Wendland C2
   with h_c = 2 dx (support 4 dx, beyond the simulation kernel's 2h = 3 dx), on a
   grid of spacing dx/2: particle-scale scatter is averaged out;
2. each contour line, resampled every dx/2 of arc length, is compared with its own
   smoothed shape: a local quadratic fit (Savitzky-Golay) over a window of
   arc length `window` (default R, the bubble radius). A quadratic follows the
   curvature of a smooth curve of radius >= R to O(w^4 / R^3), so what remains is
   the part of the interface that oscillates on wavelengths between the kernel
   support and the window;
3. `interface_oscillation` = the RMS distance between the contour and its
   smoothed shape over all its points, in dx; contour lines shorter than the
   window (droplets) are left out and counted.

    /usr/bin/python3 -m studies.interface_scale RUN_DIR [RUN_DIR ...]   # per frame
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from .frames import frame_index, read_frame

WENDLAND_2D = 7.0 / (4.0 * math.pi)


def _wendland(r: np.ndarray, h: float) -> np.ndarray:
    q = r / h
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return WENDLAND_2D / h**2 * t**4 * (2.0 * q + 1.0)


def colour_field(x, y, volume, light, dx: float, h_c: float, box):
    """The light phase's Shepard colour on a grid of spacing dx/2 over box = (x0, x1, y0, y1)."""
    from scipy.spatial import cKDTree

    s = 0.5 * dx
    gx = np.arange(box[0], box[1] + 0.5 * s, s)
    gy = np.arange(box[2], box[3] + 0.5 * s, s)
    X, Y = np.meshgrid(gx, gy)
    nodes = np.column_stack([X.ravel(), Y.ravel()])
    tree = cKDTree(np.column_stack([x, y]))
    inside = np.zeros(len(nodes))
    total = np.zeros(len(nodes))
    for k, neighbours in enumerate(tree.query_ball_point(nodes, 2.0 * h_c)):
        if not neighbours:
            continue
        nb = np.asarray(neighbours)
        w = volume[nb] * _wendland(np.hypot(x[nb] - nodes[k, 0], y[nb] - nodes[k, 1]), h_c)
        total[k] = w.sum()
        inside[k] = w[light[nb]].sum()
    colour = np.divide(inside, total, out=np.zeros_like(inside), where=total > 0)
    return gx, gy, colour.reshape(X.shape)


def contour_lines(gx, gy, colour) -> list[np.ndarray]:
    """The 1/2 contour as polylines (n x 2 arrays)."""
    import contourpy

    generator = contourpy.contour_generator(gx, gy, colour)
    return [np.asarray(line) for line in generator.lines(0.5) if len(line) > 1]


def _resample(line: np.ndarray, spacing: float) -> np.ndarray:
    seg = np.hypot(*np.diff(line, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0.0:
        return line[:1]
    t = np.linspace(0.0, s[-1], max(2, int(round(s[-1] / spacing)) + 1))
    return np.column_stack([np.interp(t, s, line[:, 0]), np.interp(t, s, line[:, 1])])


def oscillation(lines: list[np.ndarray], dx: float, window: float) -> tuple[float, int, int]:
    """(RMS distance from the smoothed shape in dx, points used, lines left out as too short)."""
    from scipy.signal import savgol_filter

    spacing = 0.5 * dx
    points = int(round(window / spacing)) | 1  # odd
    squares, used, short = 0.0, 0, 0
    for line in lines:
        closed = np.allclose(line[0], line[-1])
        r = _resample(line, spacing)
        if closed:
            r = r[:-1]
        if len(r) < points + 2:
            short += 1
            continue
        smooth = savgol_filter(r, points, 2, axis=0, mode="wrap" if closed else "interp")
        d2 = ((r - smooth) ** 2).sum(axis=1)
        squares += d2.sum()
        used += len(d2)
    return (math.sqrt(squares / used) / dx if used else math.nan), used, short


def frame_oscillation(frame: dict, dx: float, box, window: float) -> float:
    light = np.asarray(frame["phase"]) > 0.5
    volume = np.full(len(light), dx * dx)  # m/rho: the lattice volume, to the ~1% density variation
    gx, gy, colour = colour_field(np.asarray(frame["x"]), np.asarray(frame["y"]), volume, light, dx,
                                  2.0 * dx, box)
    return oscillation(contour_lines(gx, gy, colour), dx, window)[0]


def run_oscillation(run_dir: Path, dx: float, box, window: float) -> list[tuple[float, float]]:
    """(t_star, interface_oscillation) for every frame of a run."""
    return [(t, frame_oscillation(read_frame(path), dx, box, window)) for t, path in frame_index(run_dir)]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--window", type=float, default=1.0, help="smoothing window (arc length), default R = 1")
    args = parser.parse_args(argv)
    import tomllib

    for run in args.runs:
        scene = tomllib.loads((run / "scene.toml").read_text())
        dx = scene["bubble_radius"] / scene["resolution"]
        half = 0.5 * scene["tank_width"] * scene["bubble_radius"]
        box = (0.0 if scene["symmetry"] else -half, half, 0.0, scene["tank_height"] * scene["bubble_radius"])
        values = run_oscillation(run, dx, box, args.window * scene["bubble_radius"])
        print(run, " ".join(f"{t:.3f}:{v:.3f}" for t, v in values))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
