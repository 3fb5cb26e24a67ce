"""The dam break: wall pressures against Buchner 2002 and Lobovsky et al. 2014,
the front against Martin & Moyce 1952, with air and without.

    /usr/bin/python3 -m studies dam-break [--spec impact|front] [--axis resolution=40,80]
        [--out results/dam-break] [...the common options]

Spec `impact` (studies/specs/dam_break/impact.toml): the 2H x H column in the
5.366H x 2H tank with light_phase = none and air. Writes into <out>/impact/:
  snapshots_n<N>.png   water dark, air pale, at t* = 1, 2, 2.5, 3, 3.5 (both runs);
  pressure_n<N>.png    p/(rho g H) at Buchner's P1 and Lobovsky's sensors 1, 3, 4
                       against the data (time t sqrt(g/H), see the files' headers);
  front_n<N>.png       front and column height against time;
  impact.md/.csv/.json the figures of merit per run (peaks and their times).
Spec `front`: Martin & Moyce's n^2 = 2 column without air at three resolutions;
front.png (Z = x/a against T = t sqrt(2 g/a)) and front.md.
"""

from __future__ import annotations

from .sweep import Context, main as sweep_main, row, show
from .viscosity import read_reference_csv, reference_dir

STUDY = "dam-break"
SNAPSHOT_TIMES = [1.0, 2.0, 2.5, 3.0, 3.5]
SENSORS = [("p_buchner_1", "dambreak_buchner_2002_pressure_P1.csv", "Buchner 2002 P1, y = 0.2 H"),
           ("p_lobovsky_1", "dambreak_lobovsky_2014_p1.csv", "Lobovsky 2014 sensor 1, y = 0.01 H"),
           ("p_lobovsky_3", "dambreak_lobovsky_2014_p3.csv", "Lobovsky 2014 sensor 3, y = 0.1 H"),
           ("p_lobovsky_4", "dambreak_lobovsky_2014_p4.csv", "Lobovsky 2014 sensor 4, y = 0.2667 H")]
IMPACT_COLUMNS = ["light_phase", "resolution", "status", "t_star_reached", "particles", "steps",
                  "t_front_reaches_right_wall", "front_t1", "front_t2",
                  *[c for s, _, _ in SENSORS for c in (f"{s}_max", f"t_{s}_max")],
                  "force_right_max", "t_force_right_max", "wall_reflections", "wall_crossings", "wall_seconds"]
FRONT_COLUMNS = ["resolution", "status", "particles", "front_t1", "front_t2", "Z_at_T2", "Z_at_T4",
                 "wall_reflections", "wall_crossings", "wall_seconds"]
MARTIN_MOYCE = [("dambreak_martin_moyce_1952_a1.125in.csv", "a = 1.125 in", "o"),
                ("dambreak_martin_moyce_1952_a2.25in.csv", "a = 2.25 in", "s")]


def _reference(name: str) -> tuple[list[float], list[float]]:
    rows = read_reference_csv(reference_dir() / name)
    keys = list(rows[0])
    return [r[keys[0]] for r in rows], [r[keys[1]] for r in rows]


def impact(ctx: Context) -> None:
    from .frames import draw_phases, nearest_frame
    from .plots import plt

    resolutions = sorted({ctx.value(r, "resolution") for r in ctx.results})
    phases = [p for p in ("none", "air") if ctx.find(light_phase=p)]
    colours = {"none": "#1f77b4", "air": "#d62728"}
    for n in resolutions:
        runs = {p: ctx.one(light_phase=p, resolution=n) for p in phases
                if ctx.find(light_phase=p, resolution=n)}
        fig, axes = plt.subplots(len(SNAPSHOT_TIMES), len(runs), squeeze=False,
                                 figsize=(4.2 * len(runs), 1.9 * len(SNAPSHOT_TIMES)))
        for col, p in enumerate(runs):
            res = runs[p]
            for row_index, t_star in enumerate(SNAPSHOT_TIMES):
                ax = axes[row_index][col]
                t, frame = nearest_frame(res.directory, t_star)
                draw_phases(ax, frame, 1.0 / n, light_colour="#e8eef6", xlim=(0, 5.37), ylim=(0, 2))
                note = "" if abs(t - t_star) < 0.01 else f" ({res.status}, last frame)"
                ax.set_title(f"light_phase = {p}, t* = {t:.2f}{note}", fontsize=8)
        fig.tight_layout()
        ctx.figure(fig, f"snapshots_n{n}.png", f"snapshots, H/dx = {n}")

        fig, axes = plt.subplots(2, 2, figsize=(10, 7), squeeze=False)
        for ax, (probe, data, label) in zip(axes.flat, SENSORS):
            t, v = _reference(data)
            ax.plot(t, v, "k.", ms=4, label=f"{label} (data)")
            for p, res in runs.items():
                d = res.diagnostics()
                ax.plot(d["t_star"], d[probe], "-", lw=0.8, color=colours[p],
                        label=f"SPH, light_phase = {p}")
            ax.set_xlim(0, max(3.5, max(float(res.diagnostics()["t_star"][-1]) for res in runs.values())))
            ax.set_xlabel("t sqrt(g/H)")
            ax.set_ylabel("p / (rho g H)")
            ax.set_title(label, fontsize=9)
            ax.legend(fontsize=7)
        fig.suptitle(f"right-wall pressure, H/dx = {n}", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, f"pressure_n{n}.png", f"right-wall pressures against the data, H/dx = {n}")

        fig, ax = plt.subplots(figsize=(6.5, 4))
        for p, res in runs.items():
            d = res.diagnostics()
            ax.plot(d["t_star"], d["front"], "-", color=colours[p], label=f"front, {p}")
            ax.plot(d["t_star"], d["column_height"], "--", color=colours[p], label=f"column height, {p}")
        ax.set_xlabel("t sqrt(g/H)")
        ax.set_ylabel("x / H, y / H")
        ax.legend(fontsize=7)
        fig.tight_layout()
        ctx.figure(fig, f"front_n{n}.png", f"front and column height, H/dx = {n}")

    rows = [row(r, IMPACT_COLUMNS) for r in ctx.results]
    ctx.table(rows, IMPACT_COLUMNS, "impact", "Dam break: front, pressure peaks, force, per run")
    show(rows, ["light_phase", "resolution", "status", "front_t1", "front_t2", "p_buchner_1_max",
                "t_p_buchner_1_max", "p_lobovsky_1_max", "t_p_lobovsky_1_max"])


def _z_at(res, a: float, T: float) -> float:
    """Z = front/a at T = t sqrt(2 g/a), interpolated in the diagnostics (g = 1)."""
    import numpy as np

    d = res.diagnostics()
    return float(np.interp(T / (2.0 / a) ** 0.5, d["t_star"], d["front"]) / a)


def front(ctx: Context) -> None:
    from .plots import LINESTYLES, plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for name, label, marker in MARTIN_MOYCE:
        t, z = _reference(name)
        ax.plot(t, z, "k" + marker, mfc="none", ms=5, label=f"Martin & Moyce 1952, {label}")
    rows = []
    for res, linestyle in zip(sorted(ctx.results, key=lambda r: ctx.value(r, "resolution")), LINESTYLES):
        a = ctx.value(res, "column_width")
        d = res.diagnostics()
        n = ctx.value(res, "resolution")
        ax.plot([t * (2.0 / a) ** 0.5 for t in d["t_star"]], [x / a for x in d["front"]], linestyle,
                color="#1f77b4", label=f"SPH, H/dx = {n}")
        r = row(res, FRONT_COLUMNS)
        r["Z_at_T2"], r["Z_at_T4"] = _z_at(res, a, 2.0), _z_at(res, a, 4.0)
        rows.append(r)
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("Z = front / a")
    ax.set_xlim(0, 5.5)
    ax.set_ylim(1, 8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    ctx.figure(fig, "front.png", "front against Martin & Moyce 1952, n^2 = 2")
    ctx.table(rows, FRONT_COLUMNS, "front", "Dam-break front at T = 2, 4 (Martin & Moyce scaling)")
    show(rows, FRONT_COLUMNS)


ANALYSES = {"impact": impact, "front": front}


def main(argv=None) -> int:
    return sweep_main(STUDY, __doc__, ANALYSES, argv)
