"""Viscosity: the Hysing et al. (2009) benchmark, and the Reynolds number of the seed paper's bubble.

    /usr/bin/python3 -m studies viscosity --spec hysing   [--axis test_case=2] [--axis resolution=8,12,16]
    /usr/bin/python3 -m studies viscosity --spec reynolds [--axis reynolds=100,1000,10000,inf]
        [--set density_ratio=0.001] [--out results/viscosity] [...the common options]

`hysing` (studies/specs/viscosity/hysing.toml) runs hysing_bubble (every
formulation x resolutions x test cases) and writes hysing_case<N>.md/.csv/.json
(the benchmark's figures, their relative errors against MooNMD, wall time per
run), hysing_case<N>_rise_velocity.md (the rise velocity against MooNMD's at
t = 0.5 ... 2.5, and after the time shift that best fits the whole curve),
hysing_case<N>_acoustics.md (the tank's acoustic mode in the rise velocity: its
period against 2 H / c, its rms, and the peak averaged over that period) and, per test case, the centroid, rise velocity and circularity against
time next to the reference curves, the bubble at t = 3 against MooNMD's
interface and, when the runs wrote frames in between (output.frame_interval),
hysing_case<N>_shapes.png: every run's bubble at its frame times. `reynolds` (reynolds.toml) runs rising_bubble with laminar viscosity
at Re = sqrt(g (2R)^3)/nu_heavy and inviscid, every formulation:
reynolds_ratio<ratio>.md (.csv, .json), the probes side by side and snapshots.
"""

from __future__ import annotations

import math
from pathlib import Path

from . import sweep
from .runner import Result

STUDY = "viscosity"
ROOT = Path(__file__).resolve().parent.parent


def reference_dir() -> Path:
    """The published data the repository keeps (verification/references/data), or $SPH_REFERENCE."""
    import os

    return Path(os.environ.get("SPH_REFERENCE", ROOT / "verification" / "references" / "data"))


FIGURES = ["rise_velocity_max", "t_rise_velocity_max", "circularity_min", "t_circularity_min", "y_centroid_t3"]

HYSING_COLUMNS = ["test_case", "formulation", "resolution", "h_over_dx", "sound_speed_heavy", "viscous_stress",
                  "density_reinit_interval", "status", "particles", "steps", "wall_seconds",
                  *[c for f in FIGURES for c in (f, f"{f}_relative_error")], "bubble_area_change"]
REYNOLDS_COLUMNS = ["formulation", "reynolds", "status", "t_star_reached", "reason", "wall_seconds", "steps",
                    "centroid_rise", "interface_on_axis_max", "roughness_mean", "interface_gap_mean",
                    "stray_particles_max", "kinetic_energy_final"]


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


DELAY_TIMES = (0.5, 1.0, 1.5, 2.0, 2.5)
DELAY_WINDOWS = ((0.2, 0.8), (1.3, 2.5))  # the early acceleration, the deceleration after the peak
DELAY_COLUMNS = ["formulation", "resolution", "sound_speed_heavy", "h_over_dx", "viscous_stress",
                 "density_reinit_interval", "start_damping",
                 *[f"u({t})" for t in DELAY_TIMES], *[f"y_c({t})" for t in DELAY_TIMES],
                 *[f"circularity({t})" for t in DELAY_TIMES],
                 *[f"mean u in [{a}, {b}]" for a, b in DELAY_WINDOWS], "delay",
                 *[f"u({t}) delayed" for t in DELAY_TIMES]]


def best_delay(t, u, ref_t, ref_u, window=(0.3, 2.8)) -> float:
    """The shift tau (s, on a 5 ms grid in [-0.1, 0.6]) that minimises the rms of u(t) - u_ref(t - tau)
    over the window: whether an error of the rise velocity is a late history or a wrong one."""
    import numpy as np

    times = np.linspace(*window, 500)
    ours = np.interp(times, t, u)
    taus = np.arange(-0.1, 0.6 + 1e-9, 0.005)
    rms = [np.sqrt(np.mean((ours - np.interp(times - tau, ref_t, ref_u)) ** 2)) for tau in taus]
    return float(taus[int(np.argmin(rms))])


def rise_velocity_row(ctx: sweep.Context, res: Result, ref: dict) -> dict:
    """u(t)/u_MooNMD(t) - 1, y_c(t)/y_c,MooNMD(t) - 1 and the circularity at the DELAY_TIMES the run
    reached; for a run to t >= 2.8 also the means over DELAY_WINDOWS, the best delay and the
    errors after it."""
    import numpy as np

    d = res.diagnostics()
    # A damped start (start_damping) holds the bubble until t0: its times are counted from t0.
    t0 = float(ctx.value(res, "start_damping") or 0.0)
    end = float(d["t"][-1]) - t0
    row = {k: ctx.value(res, k) for k in ("formulation", "resolution", "sound_speed_heavy", "h_over_dx",
                                          "viscous_stress", "density_reinit_interval")}
    row["start_damping"] = t0

    def error(key, t, shift=0.0):
        return round(float(np.interp(t + t0, d["t"], d[key])) / float(np.interp(t - shift, ref["t"], ref[key])) - 1,
                     4)

    for t in (t for t in DELAY_TIMES if t <= end + 1e-9):
        row[f"u({t})"] = error("rise_velocity", t)
        row[f"y_c({t})"] = error("y_centroid", t)
        row[f"circularity({t})"] = round(float(np.interp(t + t0, d["t"], d["circularity"])), 4)
    if end < 2.8:  # a shortened run: no window or delay it does not cover
        return row
    tau = best_delay(d["t"] - t0, d["rise_velocity"], ref["t"], ref["rise_velocity"])
    row["delay"] = round(tau, 3)
    for a, b in DELAY_WINDOWS:
        # The mean relative error over a window: the box's acoustic modulation (+-3% of u in case 1)
        # averages out of it, where it decides a pointwise value.
        times = np.linspace(a, b, 400)
        ours = np.interp(times + t0, d["t"], d["rise_velocity"])
        row[f"mean u in [{a}, {b}]"] = round(float(np.mean(ours / np.interp(times, ref["t"], ref["rise_velocity"]) - 1)), 4)
    for t in DELAY_TIMES:
        row[f"u({t}) delayed"] = error("rise_velocity", t, tau)
    return row


# The tank's height (hysing_bubble: [0, 1] x [0, 2], walls top and bottom).
TANK_HEIGHT = 2.0
# Where the modulation is read: after the start's transient, before the late deceleration.
MODULATION_WINDOW = (0.3, 1.3)
ACOUSTIC_COLUMNS = ["formulation", "resolution", "h_over_dx", "sound_speed_heavy", "density_reinit_interval",
                    "column_period", "column_period_with_bubble", "modulation_period", "modulation_rms",
                    "u_max_error", "u_max_period_mean_error"]


def has_frames(res: Result) -> bool:
    """Whether the run wrote frames (a spec may turn them off: output.frame_interval = 0)."""
    return (res.directory / "frames" / "frames.pvd").exists()


def column_period(sound_speed: float, height: float = TANK_HEIGHT) -> float:
    """The fundamental of a column closed at both ends, 2 H / c: a standing wave of half a wavelength."""
    return 2.0 * height / sound_speed


def bubble_period_shift(c_heavy: float, c_light: float, density_ratio: float, radius: float = 0.25,
                        centre: float = 0.5, width: float = 1.0, height: float = TANK_HEIGHT) -> float:
    """The relative change of the column's fundamental period by the bubble: the Rayleigh quotient
    of the closed column's mode (displacement sin(pi y / H)) with the compressibility and the
    density averaged across the width at each height (the bubble's chord in parallel with the
    heavy fluid). Case 1 at the default sound speeds: +3.5%."""
    import numpy as np

    y = np.linspace(0.0, height, 20001)
    chord = 2.0 * np.sqrt(np.clip(radius**2 - (y - centre) ** 2, 0.0, None))
    share = chord / width
    compressibility = (1 - share) / c_heavy**2 + share / (density_ratio * c_light**2)  # x rho_heavy
    density = (1 - share) + share * density_ratio  # / rho_heavy
    u = np.sin(np.pi * y / height)
    du = np.pi / height * np.cos(np.pi * y / height)
    omega2 = np.trapz(du**2 / compressibility, y) / np.trapz(density * u**2, y)
    omega2_column = c_heavy**2 * np.trapz(du**2, y) / np.trapz(u**2, y)
    return float(np.sqrt(omega2_column / omega2) - 1.0)


def modulation(t, u, ref_t, ref_u, window=MODULATION_WINDOW) -> tuple[float, float]:
    """The dominant period and the rms of u - u_ref over the window, after a quadratic trend (the
    slow part of the error) is taken out: the oscillation that rides on the rise velocity."""
    import numpy as np

    step = 0.002
    times = np.arange(window[0], window[1], step)
    e = np.interp(times, t, u) - np.interp(times, ref_t, ref_u)
    e = e - np.polyval(np.polyfit(times, e, 2), times)
    pad = 8 * len(times)  # zero padding: the peak's frequency to an eighth of a bin
    spectrum = np.abs(np.fft.rfft(e * np.hanning(len(e)), pad))
    frequency = np.fft.rfftfreq(pad, step)
    # At least three periods in the window: a slower deviation is the flow's own (the early lag,
    # the late excess), which the quadratic trend does not wholly take out.
    lowest = int(np.ceil(3.0 / (window[1] - window[0]) * pad * step))
    k = lowest + int(np.argmax(spectrum[lowest:]))
    return float(1.0 / frequency[k]), float(np.std(e))


def period_mean(t, u, period, times):
    """u averaged over one period centred at each of `times` (trapezoidal, on the samples)."""
    import numpy as np

    out = []
    for c in times:
        m = (t >= c - period / 2) & (t <= c + period / 2)
        out.append(np.trapz(u[m], t[m]) / (t[m][-1] - t[m][0]))
    return np.array(out)


def period_mean_peak_error(t, u, ref_t, ref_u, period, window=(0.5, 1.3)) -> float:
    """The relative error of the largest one-period mean of u against the same mean of u_ref: a
    peak that an oscillation of that period does not decide."""
    import numpy as np

    times = np.linspace(*window, 161)
    ours = period_mean(np.asarray(t), np.asarray(u), period, times).max()
    reference = period_mean(np.asarray(ref_t), np.asarray(ref_u), period, times).max()
    return float(ours / reference - 1.0)


def acoustic_row(ctx: sweep.Context, res: Result, ref: dict) -> dict:
    """The column's acoustic mode in the rise velocity: its period against 2 H / c, its rms, and
    the peak's error raw and averaged over that period."""
    d = res.diagnostics()
    row = {k: ctx.value(res, k) for k in ("formulation", "resolution", "h_over_dx", "sound_speed_heavy",
                                          "density_reinit_interval")}
    period = column_period(float(row["sound_speed_heavy"]))
    measured, rms = modulation(d["t"], d["rise_velocity"], ref["t"], ref["rise_velocity"])
    u_ref_max = float(ref["rise_velocity"].max())
    shift = bubble_period_shift(float(row["sound_speed_heavy"]), float(ctx.value(res, "sound_speed_light")),
                                float(ctx.value(res, "density_ratio")))
    row.update(column_period=round(period, 4), column_period_with_bubble=round(period * (1 + shift), 4),
               modulation_period=round(measured, 4),
               modulation_rms=round(rms / u_ref_max, 4),
               u_max_error=round(float(d["rise_velocity"].max()) / u_ref_max - 1, 4),
               u_max_period_mean_error=round(period_mean_peak_error(
                   d["t"], d["rise_velocity"], ref["t"], ref["rise_velocity"], period), 4))
    return row


def hysing(ctx: sweep.Context) -> None:
    from .frames import nearest_frame
    from .plots import formulation_style, plt

    formulations = ctx.formulations
    results = ctx.results
    test_cases = list(dict.fromkeys(ctx.value(r, "test_case") for r in results))
    rows = [sweep.row(r, HYSING_COLUMNS) for r in results]
    for tc in test_cases:
        ctx.table([r for r in rows if r["test_case"] == tc], HYSING_COLUMNS, f"hysing_case{tc}",
                  f"Hysing et al. 2009, test case {tc}: the benchmark's figures")
    sweep.show(rows, ["test_case", "formulation", "resolution", "status", "wall_seconds",
                      "rise_velocity_max", "circularity_min", "y_centroid_t3",
                      "y_centroid_t3_relative_error"])

    sampled = read_reference_csv(reference_dir() / "hysing2009_sampled_curves_lethe.csv")
    probes = [("y_centroid", "centroid height y_c"), ("rise_velocity", "rise velocity u_c"),
              ("circularity", "circularity")]
    for tc in test_cases:
        ref = moonmd_series(tc)
        delay_rows = [rise_velocity_row(ctx, r, ref) for r in results if ctx.value(r, "test_case") == tc
                      and r.status == "completed"]
        ctx.table(delay_rows, DELAY_COLUMNS, f"hysing_case{tc}_rise_velocity",
                  f"test case {tc}: the rise velocity against MooNMD's at fixed times, and after "
                  f"the delay that best fits the whole curve")
        acoustic_rows = [acoustic_row(ctx, r, ref) for r in results if ctx.value(r, "test_case") == tc
                         and r.status == "completed"
                         and float(r.diagnostics()["t"][-1]) >= MODULATION_WINDOW[1]]
        ctx.table(acoustic_rows, ACOUSTIC_COLUMNS, f"hysing_case{tc}_acoustics",
                  f"test case {tc}: the column's acoustic mode in the rise velocity (period 2 H / c), "
                  f"and the peak averaged over it")
        if acoustic_rows:
            acoustic_figure(ctx, tc, ref)

        fig, axes = plt.subplots(len(formulations), 3, figsize=(14, 4 * len(formulations)),
                                 sharex=True, squeeze=False)
        for row_axes, f in zip(axes, formulations):
            for ax, (key, title) in zip(row_axes, probes):
                ax.plot(ref["t"], ref[key], "k-", lw=2.5, alpha=0.35, label="MooNMD (Hysing 2009)")
                pts = [r for r in sampled if r["case"] == f"c{tc}" and r["quantity"] == key]
                if pts:
                    ax.plot([r["t"] for r in pts], [r["value"] for r in pts], "ks", ms=3,
                            label=f"{pts[0]['group']} (sampled by Lethe)")
                for res in ctx.find(test_case=tc, formulation=f):
                    n = ctx.value(res, "resolution")
                    d = res.diagnostics()
                    ax.plot(d["t"], d[key], lw=1, label=f"R/dx = {n}"
                            + ("" if res.status == "completed" else f" ({res.status})"))
                ax.set_title(f"{formulation_style(f).label}: {title}", fontsize=9)
                ax.grid(alpha=0.3)
            row_axes[0].legend(fontsize=7)
        for ax in axes[-1]:
            ax.set_xlabel("t")
        fig.suptitle(f"Hysing et al. 2009, test case {tc}", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, f"hysing_case{tc}_probes.png",
                   f"test case {tc}: centroid, rise velocity, circularity", dpi=90)

        shape = read_reference_csv(reference_dir() / f"hysing2009_case{tc}_MooNMD_shape_t3.csv")
        fig, axes = plt.subplots(1, len(formulations), figsize=(4.5 * len(formulations), 6),
                                 squeeze=False)
        for ax, f in zip(axes[0], formulations):
            finest = max(ctx.find(test_case=tc, formulation=f),
                         key=lambda r: ctx.value(r, "resolution"))
            if not has_frames(finest):
                ax.set_axis_off()
                continue
            t, frame = nearest_frame(finest.directory, 3.0)
            light = frame["phase"] > 0.5
            ax.plot(frame["x"][light], frame["y"][light], ".", ms=2, color="tab:blue",
                    label=f"bubble particles, R/dx = {ctx.value(finest, 'resolution')}, t = {t:.2f}")
            ax.plot([r["x"] for r in shape], [r["y"] for r in shape], "k.", ms=1, label="MooNMD interface, t = 3")
            ax.plot([1 - r["x"] for r in shape], [r["y"] for r in shape], "k.", ms=1)
            ax.set_aspect("equal")
            ax.set_xlim(0, 1)
            ax.set_ylim(0.7, 1.6)
            ax.set_title(formulation_style(f).label, fontsize=9)
            ax.legend(fontsize=7, loc="lower center")
        fig.suptitle(f"test case {tc}: the bubble at t = 3", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, f"hysing_case{tc}_shape_t3.png", f"test case {tc}: the bubble at t = 3",
                   dpi=90)
        shape_history(ctx, tc)


def acoustic_figure(ctx: sweep.Context, tc, ref) -> None:
    """u / u_MooNMD - 1 against t for every completed run, one panel a resolution."""
    import numpy as np

    from .plots import plt

    runs = [r for r in ctx.results if ctx.value(r, "test_case") == tc and r.status == "completed"]
    resolutions = sorted({ctx.value(r, "resolution") for r in runs})
    fig, axes = plt.subplots(1, len(resolutions), figsize=(6 * len(resolutions), 3.8), squeeze=False)
    for ax, n in zip(axes[0], resolutions):
        for res in (r for r in runs if ctx.value(r, "resolution") == n):
            d = res.diagnostics()
            c = float(ctx.value(res, "sound_speed_heavy"))
            keep = d["t"] >= 0.1
            error = d["rise_velocity"][keep] / np.interp(d["t"][keep], ref["t"], ref["rise_velocity"]) - 1
            ax.plot(d["t"][keep], 100 * error, lw=1,
                    label=f"c = {c:g}, h/dx = {ctx.value(res, 'h_over_dx')}, "
                          f"re-init every {ctx.value(res, 'density_reinit_interval')} (2H/c = {column_period(c):.3f})")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("t")
        ax.set_ylabel("u / u_MooNMD - 1 (%)")
        ax.set_title(f"R/dx = {n}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"test case {tc}: the rise velocity's error, and the tank's acoustic mode in it", fontsize=10)
    fig.tight_layout()
    ctx.figure(fig, f"hysing_case{tc}_acoustics.png",
               f"test case {tc}: the rise velocity's error against t", dpi=90)


# At most this many frame times a run in the shape history: columns stay legible.
SHAPE_HISTORY_COLUMNS = 6


def shape_history(ctx: sweep.Context, tc) -> None:
    """The bubble of every run of test case tc at its frame times after t = 0 (one row a run),
    when the runs wrote more than the final frame: how its shape, not only its figures, goes."""
    from .frames import frame_index, read_frame
    from .plots import formulation_style, plt

    runs = [r for r in ctx.results if ctx.value(r, "test_case") == tc and r.status == "completed"
            and has_frames(r)]
    indexed = [(r, [f for f in frame_index(r.directory) if f[0] > 0.0]) for r in runs]
    indexed = [(r, frames) for r, frames in indexed if len(frames) >= 2]
    if not indexed:
        return
    columns = min(SHAPE_HISTORY_COLUMNS, max(len(frames) for _, frames in indexed))
    fig, axes = plt.subplots(len(indexed), columns, figsize=(2.4 * columns, 3.2 * len(indexed)),
                             squeeze=False)
    for row_axes, (res, frames) in zip(axes, indexed):
        # Evenly spread over the run when it wrote more frames than there are columns.
        picks = [frames[round(k * (len(frames) - 1) / max(columns - 1, 1))] for k in range(columns)]
        label = (f"{formulation_style(ctx.value(res, 'formulation')).label}, R/dx = "
                 f"{ctx.value(res, 'resolution')}, h/dx = {ctx.value(res, 'h_over_dx')}\n"
                 f"ratio {ctx.value(res, 'density_ratio'):g}, mu_2 {ctx.value(res, 'viscosity_light'):g}")
        if ctx.value(res, "start_damping"):
            label += f"\ndamped start to t = {ctx.value(res, 'start_damping'):g}"
        for ax, (t, path) in zip(row_axes, picks):
            frame = read_frame(path)
            light = frame["phase"] > 0.5
            ax.plot(frame["x"][light], frame["y"][light], ".", ms=1.5, color="tab:blue")
            ax.set_aspect("equal")
            ax.set_xlim(0, 1)
            ax.set_ylim(0.2, 1.6)
            ax.set_title(f"t = {t:.2f}", fontsize=8)
            ax.tick_params(labelsize=6)
        row_axes[0].set_ylabel(label, fontsize=7)
    fig.suptitle(f"test case {tc}: the bubble of every run", fontsize=10)
    fig.tight_layout()
    ctx.figure(fig, f"hysing_case{tc}_shapes.png", f"test case {tc}: the bubble of every run, in time",
               dpi=80)


def reynolds_row(res: Result) -> dict:
    row = sweep.row(res, REYNOLDS_COLUMNS)
    if res.status not in ("rejected", "crashed"):
        row["kinetic_energy_final"] = float(res.diagnostics()["kinetic_energy"][-1])
    return row


def reynolds(ctx: sweep.Context) -> None:
    from .frames import draw_particles, nearest_frame
    from .plots import formulation_style, plt

    formulations = ctx.formulations
    results = ctx.results
    first = results[0]
    ratio, resolution = ctx.value(first, "density_ratio"), ctx.value(first, "resolution")
    t_end = float(first.summary.get("t_end", ctx.value(first, "t_end")))
    extra = {k: v for k, v in ctx.user_sets.items() if k != "density_ratio"}
    rows = [reynolds_row(r) for r in results]
    stem = f"reynolds_ratio{ratio:g}" + "".join(f"_{k.split('.')[-1]}{v}" for k, v in extra.items())
    ctx.table(rows, REYNOLDS_COLUMNS, stem, f"Rising bubble at density ratio {ratio:g} against Re")
    sweep.show(rows, REYNOLDS_COLUMNS[:7])
    numbers = list(dict.fromkeys(ctx.value(r, "reynolds") for r in results))

    def re_label(re):
        return "inviscid" if math.isinf(re) else f"Re = {re:g}"

    probes = [("y_centroid", "bubble centroid / R"), ("interface_on_axis", "interface on the axis / R"),
              ("roughness", "interface roughness / dx"), ("kinetic_energy", "kinetic energy")]
    fig, axes = plt.subplots(len(probes), len(formulations), figsize=(5.5 * len(formulations), 11),
                             sharex=True, squeeze=False)
    for col, f in enumerate(formulations):
        for re in numbers:
            d = ctx.one(formulation=f, reynolds=re).diagnostics()
            for row, (key, title) in enumerate(probes):
                axes[row, col].plot(d["t_star"], d[key], lw=1, label=re_label(re))
                axes[row, col].set_ylabel(title, fontsize=8)
                axes[row, col].grid(alpha=0.3)
        axes[0, col].set_title(formulation_style(f).label)
        axes[-1, col].set_xlabel("t* = t sqrt(g/R)")
    axes[0, 0].legend(fontsize=7)
    settings = "".join(f", {k} = {v}" for k, v in extra.items())
    fig.suptitle(f"rising bubble, density ratio {ratio:g}, R/dx = {resolution}{settings}", fontsize=10)
    fig.tight_layout()
    ctx.figure(fig, f"{stem}_probes.png", f"probes against Re, density ratio {ratio:g}", dpi=80)

    dx = 1.0 / resolution
    for t_star in (t_end / 2, t_end):
        fig, axes = plt.subplots(len(formulations), len(numbers), squeeze=False,
                                 figsize=(2.6 * len(numbers), 6 * len(formulations)))
        for row, f in enumerate(formulations):
            for col, re in enumerate(numbers):
                ax = axes[row, col]
                res = ctx.one(formulation=f, reynolds=re)
                t, frame = nearest_frame(res.directory, t_star)
                draw_particles(ax, frame, dx, xlim=(0, 3), ylim=(0, 8))
                status = "" if res.status == "completed" else f"\n{res.status} at t* = {res.summary['t_end_reached']:.3f}"
                ax.set_title(f"{formulation_style(f).label}\n{re_label(re)}, t* = {t:.3f}{status}", fontsize=8)
        fig.suptitle(f"rising bubble, density ratio {ratio:g}, R/dx = {resolution}{settings}", fontsize=10)
        fig.tight_layout()
        ctx.figure(fig, f"{stem}_t{t_star:.3f}.png", f"snapshots at t* = {t_star:.3f} against Re",
                   dpi=80)


ANALYSES = {"hysing": hysing, "reynolds": reynolds}


def main(argv=None) -> int:
    return sweep.main(STUDY, __doc__, ANALYSES, argv)
