"""The bubble's vertical velocity layer by layer: the mean v_y of its particles in the top
half of the initial disc, binned by their initial depth below its edge (in dx), at every frame
of a run. It shows how the light phase answers the start (an acoustic ringing whose layers
move against each other) before the flow's own scale takes over.

    /usr/bin/python3 -m studies.bubble_layers RUN_DIR [--centre 0.5,0.5] [--radius 0.25]
        [--layers 0,1,2,3,4,8]

RUN_DIR is an `sph run --out` folder with frames (output.frame_interval); dx is read from
its summary.json. Particles are followed by their `id`, so a layer is the same particles
in every frame. Prints one row a frame after t = 0.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .frames import frame_index, read_frame


def layer_velocities(run_dir: Path, centre=(0.5, 0.5), radius=0.25, edges=(0, 1, 2, 3, 4, 8)):
    """[(t, [mean v_y of each layer, nan where it is empty])] for the frames after t = 0."""
    dx = json.loads((Path(run_dir) / "summary.json").read_text())["dx"]
    frames = frame_index(run_dir)
    first = read_frame(frames[0][1])
    light = first["phase"] > 0.5
    x, y = first["x"] - centre[0], first["y"] - centre[1]
    depth = (radius - np.hypot(x, y)) / dx
    top = light & (y > 0.0)
    layer_ids = [set(first["id"][top & (depth >= lo) & (depth < hi)].tolist())
                 for lo, hi in zip(edges[:-1], edges[1:])]
    rows = []
    for t, path in frames[1:]:
        f = read_frame(path)
        vy = f["velocity"][:, 1]
        means = []
        for ids in layer_ids:
            m = np.isin(f["id"], list(ids))
            means.append(float(vy[m].mean()) if m.any() else float("nan"))
        rows.append((t, means))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m studies.bubble_layers", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--centre", default="0.5,0.5", help="the disc's initial centre x,y")
    ap.add_argument("--radius", type=float, default=0.25, help="the disc's initial radius")
    ap.add_argument("--layers", default="0,1,2,3,4,8", help="depth bin edges in dx, increasing")
    a = ap.parse_args(argv)
    try:
        centre = tuple(float(v) for v in a.centre.split(","))
        edges = [float(v) for v in a.layers.split(",")]
        if len(centre) != 2 or len(edges) < 2 or any(b <= c for c, b in zip(edges, edges[1:])):
            raise ValueError
    except ValueError:
        print("error: --centre expects x,y and --layers at least two increasing numbers", file=sys.stderr)
        return 2
    if not (a.run_dir / "frames" / "frames.pvd").is_file():
        print(f"error: {a.run_dir}: no frames (run with output.frame_interval > 0)", file=sys.stderr)
        return 2
    rows = layer_velocities(a.run_dir, centre, a.radius, edges)
    labels = [f"{lo:g}-{hi:g} dx" for lo, hi in zip(edges[:-1], edges[1:])]
    print("t        " + "  ".join(f"{s:>9}" for s in labels))
    for t, means in rows:
        print(f"{t:<8.4f} " + "  ".join(f"{v:>+9.4f}" for v in means))
    return 0


if __name__ == "__main__":
    sys.exit(main())
