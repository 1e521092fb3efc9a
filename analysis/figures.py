"""Figures of an experiment, one row per variant (the first seed of each).

  chronogram OUT RUN...   particles coloured by group at six regular times (as the paper's fig. 2)
  vorticity OUT RUN...    vorticity at three times with the detected cores (red: counter-clockwise)
                          and the fixed or driven masses (grey)
  spectra OUT RUN... --obstacle G   spectrum of the wake probe and of the lift once the wake has
                                    formed (t >= 5 D / U), shedding frequency
  animation OUT.mp4 RUN...          the particles of every variant side by side, one frame per
                                    output time (at most 150, evenly spaced), 15 frames per second
  objects OUT RUN... --object G     the object's path (centre of mass) and the force of the rest on
                                    it against time; with sources, their recoil impulse
  drag OUT CRITERIA...              drag and lift on the obstacle against its speed (E5)
  refined OUT PRESENCE              the phyxel presence field at four times (paper figs. 6-8)
  strouhal OUT FIDELITY.csv         the Strouhal number of every obstacle flow against its
                                    Reynolds number, beside Roshko's and Williamson's curves
  regime_map OUT REGIME_MAP.csv     for each fluid model, which phenomenon appeared at which
                                    Reynolds and Mach numbers (one panel per phenomenon)
"""

import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter  # noqa: E402

from mifluid.analysis import criteria, signals  # noqa: E402
from mifluid.analysis.criteria.wake import (  # noqa: E402
    drag_dennis_chang,
    strouhal_roshko,
    strouhal_williamson,
    wake_length_dennis_chang,
)
from mifluid.analysis.vortices import field_cores  # noqa: E402
from mifluid.apps import workflow  # noqa: E402
from mifluid.constants import FREE  # noqa: E402
from mifluid.io import trajectory  # noqa: E402
from mifluid.io.atomic import write_atomically  # noqa: E402
from mifluid.refine.render import write_movie  # noqa: E402


# Pixels per inch of the figures: 1,000 px across a 10-inch figure, enough for a screen, and
# the quick profile's report (every figure inline) under 20 MB.
DPI = 100


def open_runs(paths):
    """(variant name, Dataset or None if the run did not complete) per path."""
    runs = []
    for path in paths:
        ds = trajectory.read(path)
        name = pathlib.Path(path).parent.name
        runs.append((name, ds if trajectory.status(ds) == "complete" else None,
                     trajectory.status(ds)))
    return runs


def failed(ax, status):
    """An empty panel that says why."""
    ax.text(0.5, 0.5, status[:100], ha="center", va="center", transform=ax.transAxes,
            fontsize=7, wrap=True)
    ax.set_axis_off()


def frames(ds, count):
    return np.linspace(0, ds.sizes["time"] - 1, count).round().astype(int)


def extent(ds):
    box = trajectory.box(ds)
    return box.lower[0], box.upper[0], box.lower[1], box.upper[1]


def panels(runs, columns, width, height):
    """A figure with a row of ``columns`` panels per run, and (row, name, Dataset) for the runs
    that completed; the rows of the others say why they are empty."""
    fig, axes = plt.subplots(len(runs), columns, figsize=(width * columns, height * len(runs) + 0.4),
                             squeeze=False, constrained_layout=True)
    completed = []
    for row, (name, ds, status) in zip(axes, runs):
        if ds is None:
            for ax in row:
                failed(ax, f"run did not complete: {status}")
        else:
            completed.append((row, name, ds))
    return fig, completed


def metres(row, last_row):
    """Axes in metres: x (m) under the last row's panels, y (m) beside each row's first; the
    tick labels small and only where a label is."""
    for k, ax in enumerate(row):
        ax.tick_params(labelsize=7, length=2)
        if k:
            ax.tick_params(labelleft=False)
        else:
            ax.set_ylabel("y (m)", fontsize=8)
        if last_row:
            ax.set_xlabel("x (m)", fontsize=8)
        else:
            ax.tick_params(labelbottom=False)


def particles(ax, ds, t, name):
    """The particles of frame ``t`` coloured by group; returns the scatter artists."""
    names = trajectory.group_names(ds)
    x0, x1, y0, y1 = extent(ds)
    artists = []
    for g, group in enumerate(names):
        chosen = ds["group"].values == g
        artists.append(ax.scatter(ds.x.values[chosen, t], ds.y.values[chosen, t], s=0.4,
                                  color=f"C{g}", label=group, rasterized=True))
    ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal",
           title=f"{name}  t = {float(ds.time[t]):.2f} s")
    ax.title.set_fontsize(7)
    return artists


def single_fluid(ds):
    """The number of the one group that holds every free mass of ``ds``, or None (several
    fluids, whose colours tell them apart)."""
    free = ds["motion"].values == FREE
    groups = np.unique(ds["group"].values[free])
    return int(groups[0]) if len(groups) == 1 else None


def chronogram(runs, columns=6):
    """Particles at ``columns`` times of each run, coloured by group; where one group is the
    whole fluid (a uniform block by group), its masses are coloured by their velocity across
    the box v_y on one symmetric scale for the figure (a street's alternating rows show)."""
    fig, completed = panels(runs, columns, 2.6, 1.7)
    fluids = {name: single_fluid(ds) for _, name, ds in completed}
    across = [np.abs(ds.vy.values[ds["group"].values == fluids[name]])
              for _, name, ds in completed if fluids[name] is not None]
    limit = float(np.nanpercentile(np.concatenate([a.ravel() for a in across]), 99)) \
        if across else 0.0
    coloured = None
    for k, (row, name, ds) in enumerate(completed):
        for ax, t in zip(row, frames(ds, columns)):
            artists = particles(ax, ds, t, name)
            fluid = fluids[name]
            if fluid is not None and limit > 0:
                chosen = ds["group"].values == fluid
                artists[fluid].remove()
                coloured = ax.scatter(ds.x.values[chosen, t], ds.y.values[chosen, t], s=0.4,
                                      c=ds.vy.values[chosen, t], cmap="RdBu_r", vmin=-limit,
                                      vmax=limit, rasterized=True, zorder=0)
        metres(row, k == len(completed) - 1)
        if fluids[name] is None or limit <= 0:
            row[0].legend(loc="upper left", fontsize=8, markerscale=8, frameon=False)
    if coloured is not None:
        fig.colorbar(coloured, ax=[row[-1] for row, _, _ in completed], shrink=0.8,
                     label="the fluid's v_y (m/s)")
    return fig


# a movie's pixels per inch: 480 x 390 pixels a panel, its 8-9 pt text readable
MOVIE_DPI = 150


def animation(runs, output, most=150, fps=15):
    """A movie (.mp4; .gif) of every completed variant side by side, written atomically."""
    completed = [(name, ds) for name, ds, _ in runs if ds is not None]
    if not completed:
        raise SystemExit("no run completed: nothing to animate")
    fig, axes = plt.subplots(1, len(completed), figsize=(3.2 * len(completed), 2.6),
                             squeeze=False, constrained_layout=True)
    count = min(most, min(ds.sizes["time"] for _, ds in completed))
    shown = [frames(ds, count) for _, ds in completed]
    scatters = [particles(ax, ds, 0, name) for ax, (name, ds) in zip(axes[0], completed)]
    metres(axes[0], True)
    handles, labels = axes[0, 0].get_legend_handles_labels()     # the groups, above the panels
    fig.legend(handles, labels, loc="outside upper center", ncols=len(labels), fontsize=8,
               markerscale=8, frameon=False)

    def draw(k):
        for ax, (name, ds), artists, picks in zip(axes[0], completed, scatters, shown):
            t = picks[k]
            for g, artist in enumerate(artists):
                chosen = ds["group"].values == g
                artist.set_offsets(np.column_stack([ds.x.values[chosen, t], ds.y.values[chosen, t]]))
            ax.set_title(f"{name}  t = {float(ds.time[t]):.2f} s", fontsize=9)
        return [a for artists in scatters for a in artists]

    fig.set_dpi(MOVIE_DPI)

    def pictures():
        for k in range(count):
            draw(k)
            fig.canvas.draw()
            if k == 0:     # its layout for every frame (constrained layout: a third of a frame)
                fig.set_layout_engine("none")
            yield np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    write_movie(pictures(), output, fps)
    plt.close(fig)


def objects(runs, group):
    """Path of ``group``'s centre of mass per variant, the force on it, and sources' recoil."""
    with_sources = any(ds is not None and "sources" in ds.dims for _, ds, _ in runs)
    fig, axes = plt.subplots(1, 3 if with_sources else 2, figsize=(12 if with_sources else 8, 3.8),
                             constrained_layout=True)
    path_ax, force_ax = axes[0], axes[1]
    for k, (name, ds, status) in enumerate(runs):
        if ds is None:
            path_ax.plot([], [], color=f"C{k}", label=f"{name}: {status[:40]}")
            continue
        centre = criteria.centre_track(ds, group).T
        path_ax.plot(*centre, color=f"C{k}", label=name)
        path_ax.plot(centre[0][0], centre[1][0], "o", color=f"C{k}", ms=3)
        index = trajectory.group_index(ds, group)
        force = np.hypot(ds.group_force_x.values[index], ds.group_force_y.values[index])
        force_ax.plot(ds.time.values, force, color=f"C{k}", lw=0.8, label=name)
        if with_sources and "sources" in ds.dims:
            for j, source in enumerate(ds["source_name"].values):
                impulse = np.hypot(ds.source_impulse_x.values[j], ds.source_impulse_y.values[j])
                axes[2].plot(ds.time.values, impulse, color=f"C{k}", label=f"{name}: {source}")
    # equal axes that fill the panel (the data limits widen, not the box narrows)
    path_ax.set(xlabel="x (m)", ylabel="y (m)", title=f"centre of {group} (dot: start)")
    path_ax.set_aspect("equal", adjustable="datalim")
    force_ax.set(xlabel="time (s)", ylabel="|force| (N)",
                 title=f"force of the other groups on {group}")
    handles, labels = path_ax.get_legend_handles_labels()      # one key for every panel
    fig.legend(handles, labels, fontsize=8, loc="outside upper center", ncols=len(labels),
               frameon=False)
    if with_sources:
        axes[2].set(xlabel="time (s)", ylabel="|impulse| (N s)", title="recoil impulse of the sources")
        axes[2].legend(fontsize=8)
    return fig


def refined(path, columns=4):
    """The presence field at ``columns`` regular times, light proportional to deformation (a
    smoke wire drawn in orange where the smoke was released by one)."""
    from mifluid.refine.render import image, record_scale
    field = trajectory.read(path)
    frames = field["presence"].values
    scale = record_scale(frames)
    ny, nx = frames.shape[1:]
    fig, axes = plt.subplots(1, columns, figsize=(2.8 * columns, 2.8 * ny / nx + 0.5),
                             squeeze=False, constrained_layout=True)
    x0, x1 = float(field.x[0]), float(field.x[-1])
    y0, y1 = float(field.y[0]), float(field.y[-1])
    for ax, t in zip(axes[0], np.linspace(0, len(frames) - 1, columns + 1).round().astype(int)[1:]):
        ax.imshow(image(frames[t], scale, oversample=2), extent=(x0, x1, y0, y1))
        if "smoke_wire_x" in field.attrs:          # where the smoke is released
            ax.plot([field.attrs["smoke_wire_x"]] * 2, field.attrs["smoke_wire_y"],
                    color="tab:orange", lw=0.8)
        ax.set(title=f"{field.attrs['preset']}  t = {float(field.time[t]):.2f} s")
        ax.title.set_fontsize(8)
    metres(axes[0], True)
    return fig


def drag(records):
    """Drag (± standard error) and rms lift on the obstacle against its speed."""
    fig, ax = plt.subplots(figsize=(4.5, 3.2), constrained_layout=True)
    points = []
    for record in records:
        found = next((v for v in record["verdicts"] if v["phenomenon"] == "two_way_force"), None)
        if found is not None:
            d = found["details"]
            points.append((d["flow_speed_m_s"], d["drag_N"], d["drag_stderr_N"], d["lift_rms_N"],
                           d["drag_coefficient"]))
    if not points:
        failed(ax, "no run measured the drag")
        return fig
    speed, force, error, lift, coefficient = np.array(sorted(points)).T
    ax.errorbar(speed, force, yerr=error, fmt="o-", capsize=3, label="drag")
    ax.plot(speed, lift, "s--", label="lift (rms)")
    for u, f, c in zip(speed, force, coefficient):
        ax.annotate(f"C_d = {c:.2f}", (u, f), textcoords="offset points", xytext=(4, -10),
                    fontsize=8)
    ax.set(xlabel="obstacle speed relative to the fluid (m/s)", ylabel="force (N)",
           title="the fluid pushes back on the moved obstacle")
    ax.legend(fontsize=8)
    return fig


def strouhal(table):
    """St (± standard error) against Re with the classical cylinder curves; filled markers
    inside the experiment's regime, open outside; grey where no street was confirmed. Beside
    it, the closed wake's length and C_d against Dennis & Chang's (1970) steady solutions
    below onset (unconfined). Each case is numbered alike in the three panels, its Mach number,
    blockage D / H and medium in the key beneath."""
    obstacles = table[(table.phenomenon == "von_karman") & table.reynolds.notna()]
    cases = list(dict.fromkeys(zip(obstacles.experiment, obstacles.variant)))
    number = {case: n for n, case in enumerate(cases, start=1)}
    lines = -(-len(cases) // 2)                  # the key's lines per column (two columns)
    fig = plt.figure(figsize=(13.5, 4.6 + 0.17 * lines), constrained_layout=True)
    grid = fig.add_gridspec(2, 3, height_ratios=[4.2, 0.2 + 0.17 * lines])
    ax, wake_ax, drag_ax = (fig.add_subplot(grid[0, k]) for k in range(3))
    key = fig.add_subplot(grid[1, :])            # the key beneath, across the figure
    re = np.geomspace(45, 200, 300)
    ax.plot(re, strouhal_williamson(re), "k-", label="Williamson (1988)")
    ax.plot(re, strouhal_roshko(re), "k--", label="Roshko (1954)")
    wakes = obstacles[obstacles.measured.notna()]
    for _, wake in wakes.iterrows():
        colour = "tab:blue" if wake.passed else "0.55"
        inside = wake.regime == "inside"
        ax.errorbar(wake.reynolds, wake.measured, yerr=0 if np.isnan(wake.stderr) else wake.stderr,
                    fmt="o", color=colour, mfc=colour if inside else "white", capsize=2)
    ax.plot([], [], "o", color="tab:blue", label="street confirmed")
    ax.plot([], [], "o", color="0.55", label="not confirmed (probe frequency only)")
    ax.plot([], [], "o", color="k", mfc="white", label="open: outside its regime")
    ax.set(xscale="log", xlabel="Reynolds number U D / ν", ylabel="Strouhal number f D / U",
           title="Strouhal number against Re")
    number_points(ax, [(w.reynolds, w.measured, number[w.experiment, w.variant])
                       for _, w in wakes.iterrows()])
    if wakes.empty:
        ax.text(0.5, 0.5, "no obstacle flow with a measured Re and St", ha="center",
                transform=ax.transAxes)
    ax.legend(fontsize=8, loc="best")
    steady = np.linspace(10, 40, 100)
    for panel, column, curve, label, title in (
            (wake_ax, "wake_length_d", wake_length_dennis_chang, "closed wake length L / D",
             "the closed wake (steady below onset)"),
            (drag_ax, "drag_coefficient", drag_dennis_chang, "drag coefficient C_d",
             "the drag")):
        panel.plot(steady, curve(steady), "k-", label="Dennis & Chang (1970), unconfined")
        points = obstacles[obstacles[column].notna()] if column in obstacles else obstacles[:0]
        for _, wake in points.iterrows():
            inside = wake.regime == "inside"
            panel.plot(wake.reynolds, wake[column], "o", color="tab:red",
                       mfc="tab:red" if inside else "white")
        panel.set(xscale="log", xlabel="Reynolds number U D / ν", ylabel=label, title=title)
        number_points(panel, [(w.reynolds, w[column], number[w.experiment, w.variant])
                              for _, w in points.iterrows()])
        panel.legend(fontsize=8, loc="upper left")
    for panel in (ax, wake_ax, drag_ax):
        panel.grid(alpha=0.3, which="both")
        panel.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        panel.xaxis.set_major_formatter(ScalarFormatter())
        panel.xaxis.set_minor_formatter(NullFormatter())
    entries = []
    for (experiment, variant), n in number.items():
        row = obstacles[(obstacles.experiment == experiment)
                        & (obstacles.variant == variant)].iloc[0]
        mach = f"Ma {row.mach:.2g}" if np.isfinite(row.mach) else "no sound"
        state = row.get("medium_state") if isinstance(row.get("medium_state"), str) else "unknown"
        entries.append(f"{n:>2}  {experiment} {variant}: Re {row.reynolds:.3g}, {mach}, "
                       f"D/H {row.blockage:.2f}, {state}")
    key.axis("off")
    for left, part in zip((0, 0.5), np.array_split(np.array(entries, dtype=object), 2)):
        key.text(left, 1, "\n".join(part), fontsize=8, va="top", ha="left", family="monospace",
                 transform=key.transAxes)
    return fig


# Points nearer than this on screen (pixels at DPI) share one number label.
LABEL_PIXELS = 9


def number_points(ax, points):
    """Label each (x, y, number) of ``points`` on ``ax`` with its number; points within
    ``LABEL_PIXELS`` of a labelled one on both axes join its label ("3,4"). Call it once the
    axes' scales and limits are set."""
    ax.autoscale_view()
    labels = []                          # [pixel x, pixel y, x, y, numbers]
    for x, y, n in points:
        if not (np.isfinite(x) and np.isfinite(y)):
            continue
        px, py = ax.transData.transform((x, y))
        near = next((label for label in labels if abs(label[0] - px) < LABEL_PIXELS
                     and abs(label[1] - py) < LABEL_PIXELS), None)
        if near is None:
            labels.append([px, py, x, y, [n]])
        else:
            near[4].append(n)
    for _, _, x, y, numbers in labels:
        ax.annotate(",".join(map(str, numbers)), (x, y), fontsize=8, xytext=(5, 3),
                    textcoords="offset points")


PHENOMENON_TITLES = {"von_karman": "Kármán street", "kelvin_helmholtz": "Kelvin-Helmholtz roll-up",
                     "curls": "curls"}
NO_SOUND = 0.03         # where a fluid without sound (Ma undefined) is drawn on the Ma axis


STATE_MARKERS = {"liquid": "o", "gas": "^", "glass": "s", "crystal": "D", "unknown": "X"}


def regime_map(table):
    """Re against Ma of every case whose regime bounds a phenomenon, one panel per phenomenon,
    its target regime shaded (Re above its least, Ma below its largest): colour the fluid's
    model, the marker the state of its medium, filled where the phenomenon appeared, ringed
    inside the case's regime; each point numbered, its case in the key beneath ("Re ≥" where
    the fluid did not damp its shear wave: a lower bound); a fluid without sound below the
    axis."""
    phenomena = [p for p in PHENOMENON_TITLES if p in set(table.phenomenon)] or ["von_karman"]
    rows_of = {p: table[(table.phenomenon == p) & table.reynolds.notna()] for p in phenomena}
    lines = max([len(rows) for rows in rows_of.values()] + [1])
    fig, axes = plt.subplots(2, len(phenomena), figsize=(4.8 * len(phenomena), 4.4 + 0.17 * lines),
                             constrained_layout=True, squeeze=False, sharey="row",
                             height_ratios=[4.2, 0.2 + 0.17 * lines])
    models = sorted(set(table.model))
    colours = {m: plt.cm.tab10(i % 10) for i, m in enumerate(models)}
    states = set(table.get("medium_state", []))
    for ax, key, phenomenon in zip(axes[0], axes[1], phenomena):
        rows = rows_of[phenomenon]
        targets = rows[["target_reynolds_min", "target_mach_max"]].drop_duplicates() if \
            "target_reynolds_min" in rows else []
        lows = [t for t in getattr(targets, "target_reynolds_min", []) if np.isfinite(t)]
        span = list(rows.reynolds) + lows or [1.0]
        right = 10 * max(span)
        for _, target in getattr(targets, "iterrows", lambda: [])():
            low = target.target_reynolds_min if np.isfinite(target.target_reynolds_min) else 1e-3
            high = target.target_mach_max if np.isfinite(target.target_mach_max) else 20
            ax.fill_between([low, right], 0.045, high, color="tab:green", alpha=0.08, lw=0)
            ax.plot([low, low, right], [0.045, high, high], color="tab:green", lw=0.8, ls="--")
        entries, points = [], []
        for number, (_, row) in enumerate(rows.iterrows(), start=1):
            colour = colours[row.model]
            mach = row.mach if np.isfinite(row.mach) else NO_SOUND
            state = row.get("medium_state", "unknown")
            state = state if state in STATE_MARKERS else "unknown"
            if row.inside_regime:
                ax.plot(row.reynolds, mach, "o", ms=13, mfc="none", mec="k", mew=1.0)
            ax.plot(row.reynolds, mach, STATE_MARKERS[state], ms=7, color=colour,
                    mfc=colour if row.shown else "white", mew=1.5)
            points.append((row.reynolds, mach, number))
            at_least = ", Re ≥" if row.reynolds_is_lower_bound else ""
            entries.append(f"{number}  {row.experiment} {row.case} ({state}{at_least})")
        ax.axhspan(0.02, 0.045, color="0.9", zorder=0)
        ax.text(0.98, NO_SOUND, "no sound", transform=ax.get_yaxis_transform(), fontsize=8,
                va="center", ha="right")
        ax.set(xscale="log", yscale="log", ylim=(0.02, 20), xlim=(min(span) / 3, right),
               xlabel="Reynolds number (the phenomenon's own U and L)",
               title=PHENOMENON_TITLES[phenomenon])
        number_points(ax, points)
        ax.grid(alpha=0.3, which="both")
        if rows.empty:
            ax.text(0.5, 0.5, "no case measured", ha="center", transform=ax.transAxes)
        key.axis("off")
        key.text(0, 1, "\n".join(entries), fontsize=8, va="top", ha="left", family="monospace",
                 transform=key.transAxes)
    axes[0][0].set_ylabel("Mach number U / c")
    handles = [plt.Line2D([], [], ls="", marker="o", color=colours[m], label=m) for m in models]
    handles += [plt.Line2D([], [], ls="", marker=STATE_MARKERS[s], color="k", mfc="white", label=s)
                for s in STATE_MARKERS if s in states or s in ("liquid", "glass")]
    handles += [plt.Line2D([], [], ls="", marker="o", color="k", label="filled: appeared"),
                plt.Line2D([], [], ls="", marker="o", ms=11, mfc="none", mec="k",
                           label="ringed: inside its regime"),
                plt.Rectangle((0, 0), 1, 1, color="tab:green", alpha=0.2, label="target regime")]
    fig.legend(handles=handles, fontsize=8, loc="outside upper center", ncols=6)
    return fig


# vorticity: red counter-clockwise, blue clockwise, white none; grey where no fluid is
VORTICITY_MAP = plt.get_cmap("RdBu_r").with_extremes(bad="0.55")


def vorticity(runs, fields, columns=3):
    """Vorticity of each run's judged field (``fields``: the judge's field files, one per run),
    on one symmetric colour scale for every panel (the 99th percentile of |ω| over all the
    runs), grey where the field has no fluid, axes in metres."""
    fig, completed = panels(runs, columns, 3.4, 1.9)
    by_run = {name: trajectory.read(path) for (name, _, _), path in zip(runs, fields)}
    magnitudes = [np.abs(by_run[name].vorticity.values) for _, name, _ in completed]
    limit = float(np.nanpercentile(np.concatenate([m.ravel() for m in magnitudes]), 99)) \
        if magnitudes else 1.0
    limit = limit if limit > 0 else 1.0
    image = None
    for k, (row, name, ds) in enumerate(completed):
        field = by_run[name]
        omega = field.vorticity.values
        for ax, t in zip(row, frames(ds, columns + 1)[1:]):
            image = ax.imshow(omega[t], origin="lower", cmap=VORTICITY_MAP, vmin=-limit,
                              vmax=limit, extent=extent(ds), interpolation="nearest")
            solid = ds["motion"].values != FREE              # fixed and driven masses: objects
            ax.scatter(ds.x.values[solid, t], ds.y.values[solid, t], s=0.5, color="k")
            cores = field_cores(field, t)
            for core in cores:
                ax.add_patch(Circle((core.x, core.y), core.radius, fill=False, lw=0.8,
                                    color="darkred" if core.sign > 0 else "navy"))
            ax.set(title=f"{name}  t = {float(ds.time[t]):.2f} s, {len(cores)} cores")
            ax.title.set_fontsize(7)
        metres(row, k == len(completed) - 1)
    if image is not None:
        fig.colorbar(image, ax=[row[-1] for row, _, _ in completed],
                     label="vorticity (1/s); grey: no fluid", shrink=0.8)
    return fig


# the spectra's band: up to St = f D / U of 1, four to five times a street's (0.2-0.25)
SPECTRUM_STROUHAL = 1.0


def spectra(runs, obstacle, fields, records=None):
    """Periodograms of the wake probe and the lift once the wake has formed, up to
    :data:`SPECTRUM_STROUHAL` U / D, marking the shedding frequency the Von Kármán criterion
    accepted (its verdict in ``records``, the judge's criteria, one per run: the probe's where
    it found one, the lift's where it also confirmed it) and no other."""
    fig, axes = plt.subplots(len(runs), 1, figsize=(10, 1.8 * len(runs) + 0.4), squeeze=False,
                             constrained_layout=True)
    records = records if records is not None else [None] * len(runs)
    for (ax,), (name, ds, status), path, record in zip(axes, runs, fields, records):
        if ds is None:
            failed(ax, f"run did not complete: {status}")
            continue
        judged = next((v["details"] for v in (record or {}).get("verdicts", [])
                       if v["phenomenon"] == "von_karman"), {})
        # the D and U the criterion used (a solid body's D as the fluid sees it), else the wake's
        geometry = criteria.wake(ds, obstacle, judged.get("diameter_m"),
                                 judged.get("flow_speed_m_s"))
        field = trajectory.read(path)
        formed = criteria.wake_formed(ds.time.values, geometry)
        if formed.sum() < 8:
            start = criteria.formation_time(ds.time.values, geometry)
            failed(ax, f"{name}: the wake forms at t = {start:.3g} s (5 D/U), after the run")
            continue
        times = ds.time.values[formed]
        signals_ = {"probe": ("probe v (2 D behind)",
                              criteria.probe_signal(field, geometry)[formed])}
        if "group_force_x" in ds:
            signals_["lift"] = ("lift", criteria.force_along(ds, obstacle, geometry.across)[formed])
        accepted = accepted_frequencies(judged)
        band = SPECTRUM_STROUHAL * geometry.speed / geometry.diameter
        for k, (key, (label, values)) in enumerate(signals_.items()):
            freqs, power = signals.periodogram(times, values)
            inside = (freqs > 0) & (freqs <= band)
            ax.semilogy(freqs[inside], power[inside] / power[inside].max(), color=f"C{k}",
                        label=label)
            if key in accepted:
                st = accepted[key] * geometry.diameter / geometry.speed
                ax.axvline(accepted[key], color=f"C{k}", ls="--", lw=0.8,
                           label=f"{label}: f = {accepted[key]:.3g} Hz, St = {st:.3g} "
                                 "(the criterion's)")
        ax.set(xlabel="frequency (Hz)", ylabel="power (normalised)", xlim=(0, band),
               title=f"{name}: D = {geometry.diameter:.3g} m, U = {geometry.speed:.3g} m/s"
               + ("" if accepted else "; the criterion accepted no shedding frequency"))
        ax.title.set_fontsize(8)
        ax.tick_params(labelsize=8)
        ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    return fig


def accepted_frequencies(details):
    """The shedding frequencies (Hz) the Von Kármán criterion accepted, from its verdict's
    ``details``: the probe's where it found one (``check_frequency``), the lift's where it
    also oscillates at it (``check_lift``, with a lift frequency); {} without a verdict."""
    if not details.get("check_frequency"):
        return {}
    accepted = {"probe": details["probe_frequency_hz"]}
    if details.get("check_lift") and details.get("lift_valid"):
        accepted["lift"] = details["lift_frequency_hz"]
    return accepted


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("kind", choices=["chronogram", "vorticity", "spectra", "animation",
                                         "objects", "drag", "refined", "strouhal",
                                         "regime_map"])
    parser.add_argument("output", type=pathlib.Path)
    parser.add_argument("runs", nargs="+", type=pathlib.Path,
                        help="result files (drag: criteria JSON files; strouhal: "
                             "results/fidelity.csv; regime_map: results/regime_map.csv)")
    parser.add_argument("--obstacle", help="obstacle group (spectra)")
    parser.add_argument("--object", help="the object's group (objects)")
    parser.add_argument("--fields", nargs="+", type=pathlib.Path, default=[],
                        help="the judge's field files of the runs, in the same order (vorticity, "
                             "spectra)")
    parser.add_argument("--criteria", nargs="+", type=pathlib.Path, default=None,
                        help="the judge's criteria of the runs, in the same order (spectra: the "
                             "frequency the criterion accepted)")
    parser.add_argument("--movie", type=pathlib.Path,
                        help="also the presence field's animation, a movie: .mp4 (refined)")
    args = parser.parse_args(argv)
    if args.kind == "drag":
        fig = drag([json.loads(path.read_text()) for path in args.runs])
    elif args.kind in ("strouhal", "regime_map"):
        import pandas as pd
        fig = (strouhal if args.kind == "strouhal" else regime_map)(pd.read_csv(args.runs[0]))
    elif args.kind == "refined":
        fig = refined(args.runs[0])
        if args.movie is not None:
            from mifluid.refine.render import record_scale, write_animation
            frames = trajectory.read(args.runs[0])["presence"].values
            write_animation(frames, args.movie, record_scale(frames), oversample=2)
    else:
        runs = open_runs(args.runs)
    if args.kind == "animation":
        animation(runs, args.output)
        print(f"{args.output}: {len(runs)} runs")
        return 0
    if args.kind == "spectra":
        fig = spectra(runs, args.obstacle, args.fields,
                      None if args.criteria is None else
                      [json.loads(path.read_text()) for path in args.criteria])
    elif args.kind == "objects":
        fig = objects(runs, args.object)
    elif args.kind not in ("drag", "refined", "strouhal", "regime_map"):
        fig = chronogram(runs) if args.kind == "chronogram" else vorticity(runs, args.fields)
    write_atomically(args.output, lambda temporary: fig.savefig(temporary, dpi=DPI, format="png"))
    print(f"{args.output}: {len(args.runs)} inputs")
    return 0


def rule_arguments(snakemake):
    """The command line of a figure job: the figure's kind is the rule's name."""
    kind = {"refined_figure": "refined"}.get(snakemake.rule, snakemake.rule)
    runs = snakemake.input.runs
    words = [kind, snakemake.output[0], *([runs] if isinstance(runs, str) else runs)]
    for option in ("obstacle", "object"):
        if option in snakemake.params.keys():
            words += [f"--{option}", snakemake.params[option]]
    if "fields" in snakemake.input.keys():
        words += ["--fields", *snakemake.input.fields]
    if "criteria" in snakemake.input.keys():
        words += ["--criteria", *snakemake.input.criteria]
    if "movie" in snakemake.output.keys():
        words += ["--movie", snakemake.output.movie]
    return words


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))
