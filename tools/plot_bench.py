#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Draws the figures of `shadowkit bench` from its bench.json, with matplotlib.

    python3 plot_bench.py BENCH_JSON [--out DIR]

`shadowkit bench` runs this script itself after writing bench.json; run it by hand to draw
the figures again (other sizes, other formats) or on a machine that has matplotlib
(Debian: apt-get install python3-matplotlib). The figures go next to the JSON unless --out
says otherwise:

- a single-view bench: fig8_error.png (error against rt per shadow-map samples, after the
  irregular z-buffer paper's Figure 8), fig11_overdraw.png and fig12_passes.png (Chan and
  Durand 2004, Figures 11 and 12);
- a bench --orbit: fig7_fill.png, fig7_time.png and fig9_slices.png (Lloyd et al. 2004,
  Figures 7 and 9), and asm_progressive.png (adaptive shadow maps refining a still view,
  Fernando et al. 2001).

Exit status: 0 drawn, 1 unreadable or unexpected JSON, 2 bad usage, 3 matplotlib missing
(bench then tries another interpreter, or says how to get the figures).
"""

import argparse
import json
import math
import os
import sys
import tempfile

EXIT_NO_MATPLOTLIB = 3

try:
    from matplotlib import ticker
    from matplotlib.figure import Figure
except ImportError as error:
    print(f"plot_bench.py: matplotlib is missing ({error}); "
          "on Debian: apt-get install python3-matplotlib", file=sys.stderr)
    sys.exit(EXIT_NO_MATPLOTLIB)

# 900 x 540 pixels, the size the figures have always had.
FIGURE_INCHES = (9.0, 5.4)
DPI = 100


def colour(index):
    """The index-th colour of matplotlib's default cycle: one meaning, one colour."""
    return f"C{index % 10}"


def drawable(value):
    return isinstance(value, (int, float)) and math.isfinite(value)


def new_figure(title):
    figure = Figure(figsize=FIGURE_INCHES, dpi=DPI, layout="constrained")
    # The title above the figure, so the legend fits between it and the plot.
    figure.suptitle(title)
    axes = figure.add_subplot()
    axes.grid(True, color="0.88")
    axes.set_axisbelow(True)
    return figure, axes


def log2_axis(axes, plain_numbers):
    """Powers of two evenly spaced: resolutions and slice counts read as numbers, sample
    counts (up to millions) as powers of two."""
    axes.set_xscale("log", base=2)
    if plain_numbers:
        axes.xaxis.set_major_formatter(ticker.StrMethodFormatter("{x:g}"))
        axes.xaxis.set_minor_formatter(ticker.NullFormatter())


def plot_series(axes, points, **style):
    points = [(x, y) for x, y in points if drawable(x) and drawable(y)]
    if not points:
        return False
    xs, ys = zip(*points)
    dashed = style.pop("dashed", False)
    # A dashed reference line needs no markers, unless it is a single point.
    marker = "o" if not dashed or len(points) == 1 else None
    axes.plot(xs, ys, linestyle="--" if dashed else "-", marker=marker, markersize=4, **style)
    return True


def finish_axes(axes, drew, right=None):
    """Legend of both axes above the plot, y axes from 0, 'no data' on an empty chart."""
    handles, labels = axes.get_legend_handles_labels()
    if right is not None:
        more_handles, more_labels = right.get_legend_handles_labels()
        handles += more_handles
        labels += more_labels
        right.set_ylim(bottom=0)
    if handles:
        axes.legend(handles, labels, loc="lower left", bbox_to_anchor=(0, 1.02, 1, 0.2),
                    mode="expand", ncol=min(len(handles), 4), frameon=False, fontsize="small")
    if not drew:
        axes.text(0.5, 0.5, "no data", transform=axes.transAxes, ha="center", va="center")
    # Every quantity here is a count, a time or a share: it reads from 0.
    axes.set_ylim(bottom=0)


def runs_of(bench, method):
    return [run for run in bench["runs"] if run["method"] == method]


def run_label(run):
    size = run["shadow_map"]
    return run["method"] if size is None else f"{run['method']}@{size}"


def frames_text(frames):
    return f"{frames} frame" if frames == 1 else f"{frames} frames"


# ---- A single view: Figures 8, 11 and 12 ----


def zfail_points(bench, hybrid):
    """sv-zfail's overdraw does not depend on the shadow map: a flat line over the sizes, from
    its own run, else from what hybrid reports plain z-fail would have cost."""
    zfail = runs_of(bench, "sv-zfail")
    sizes = bench["shadow_maps"]
    if zfail:
        overdraw = zfail[0]["overdraw"]
        return [(size, overdraw) for size in sorted({sizes[0], sizes[-1]})]
    return [(run["shadow_map"], run["zfail_overdraw"]) for run in hybrid
            if run["zfail_overdraw"] is not None]


def overdraw_figure(bench):
    hybrid = runs_of(bench, "hybrid")
    zfail = zfail_points(bench, hybrid)
    title = "Fig. 11: overdraw per shadow-map resolution"
    if not hybrid:
        title += " (no hybrid run: sv-zfail only)" if zfail else " (no hybrid or sv-zfail run)"
    figure, axes = new_figure(title)
    log2_axis(axes, plain_numbers=True)
    axes.set_xlabel("shadow-map resolution (texels per side)")
    axes.set_ylabel("overdraw (fragments / pixel)")
    # Fixed colours per meaning, so figures of different runs read alike.
    drew = plot_series(axes, [(run["shadow_map"], run["overdraw"]) for run in hybrid],
                       label="hybrid overdraw", color=colour(0))
    drew |= plot_series(axes, zfail, label="sv-zfail overdraw", color=colour(1), dashed=True)
    silhouette = [(run["shadow_map"], 100.0 * run["silhouette_fraction"]) for run in hybrid
                  if run["silhouette_fraction"] is not None]
    right = None
    if silhouette:
        right = axes.twinx()
        right.set_ylabel("silhouette pixels (% of image)")
        drew |= plot_series(right, silhouette, label="silhouette pixels %", color=colour(2))
    finish_axes(axes, drew, right)
    return figure


def light_samples(bench, run):
    """A map's texels (times its views: six cube faces for a point light) for sm and the
    hybrids, as many 32-bit texels as asm's memory cap holds (its run is labelled with the
    map of the same memory), the eye's visible points for izb."""
    if run["shadow_map"] is not None:
        return run["shadow_map"] ** 2 * bench["map_views"]
    return run.get("izb_samples")


def error_figure(bench):
    """Differing mask pixels on the left axis, the RMS image error (dashed) on the right."""
    series = []  # (method, [(samples, run)]) for the methods that ran
    for method in ("sm", "asm", "hybrid", "cc-hybrid", "izb"):
        runs = [(light_samples(bench, run), run) for run in runs_of(bench, method)]
        runs = [(samples, run) for samples, run in runs if drawable(samples) and samples > 0]
        if runs:
            series.append((method, runs))
    title = "Fig. 8: error against rt per shadow-map samples"
    figure, axes = new_figure(title if series else title + " (no sm, asm, hybrid or izb run)")
    log2_axis(axes, plain_numbers=False)
    axes.set_xlabel("shadow-map samples (asm: the 32-bit texels of its memory)")
    axes.set_ylabel("differing pixels (%)")
    right = axes.twinx()
    right.set_ylabel("RMS image error")
    for index, (method, runs) in enumerate(series):
        plot_series(axes, [(s, 100.0 * run["differing_fraction"]) for s, run in runs],
                    label=f"{method} differing", color=colour(index))
        plot_series(right, [(s, run["image_l2"]) for s, run in runs], label=f"{method} RMS",
                    color=colour(index), dashed=True)
    finish_axes(axes, bool(series), right)
    return figure


def passes_figure(bench):
    """One bar per run, its passes stacked in order, its total (the median of the frames'
    totals, not the sum of the medians) above it; one pass, one colour in every bar."""
    figure, axes = new_figure(
        f"Fig. 12: GPU time per pass, median of {frames_text(bench['frames'])}, "
        f"{bench['width']}x{bench['height']}")
    axes.set_ylabel("GPU ms")
    axes.grid(False, axis="x")
    passes = []
    for run in bench["runs"]:
        passes += [name for name in run["gpu_ms"] if name != "total" and name not in passes]
    labels = [run_label(run).replace("@", "\n@") for run in bench["runs"]]
    positions = range(len(labels))
    bottoms = [0.0] * len(labels)
    for index, name in enumerate(passes):
        heights = [run["gpu_ms"].get(name, 0.0) for run in bench["runs"]]
        axes.bar(positions, heights, bottom=bottoms, label=name, color=colour(index))
        bottoms = [b + h for b, h in zip(bottoms, heights)]
    highest = 0.0
    for position, run, top in zip(positions, bench["runs"], bottoms):
        total = run["gpu_ms"].get("total", top)
        highest = max(highest, top, total)
        axes.annotate(f"{total:.2f}" if total < 10 else f"{total:.1f}", (position, max(top, total)),
                      xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                      fontsize="small")
    axes.set_xticks(list(positions), labels)
    finish_axes(axes, bool(labels))
    if highest > 0:
        axes.set_ylim(top=1.08 * highest)  # room for the totals above the bars
    return figure


# ---- An orbit: Figures 7 and 9 ----


def orbit_figure(orbit, fill):
    figure, axes = new_figure("Fig. 7: shadow-volume fill per frame" if fill else
                              "Fig. 7: shadow-volume time per frame")
    axes.set_xlabel("frame")
    axes.set_ylabel("fill (volume fragments)" if fill else "shadow-volume GPU ms")
    axes.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    drew = False
    for index, run in enumerate(orbit["runs"]):
        values = [frame["fill_pixels" if fill else "sv_ms"] for frame in run["frames"]]
        drew |= plot_series(axes, list(enumerate(values)), label=run["method"],
                            color=colour(index))
    finish_axes(axes, drew)
    return figure


def slices_figure(orbit):
    figure, axes = new_figure("Fig. 9: cc-discrete time per number of slices")
    log2_axis(axes, plain_numbers=True)
    axes.set_xlabel("slices")
    axes.set_ylabel("GPU ms")
    slices = orbit["slices"]
    drew = plot_series(axes, [(s["slices"], s["sv_ms"]) for s in slices],
                       label="shadow volumes + slice queries", color=colour(0))
    drew |= plot_series(axes, [(s["slices"], s["total_ms"]) for s in slices], label="total",
                        color=colour(1), dashed=True)
    finish_axes(axes, drew)
    return figure


def asm_progressive_figure(orbit):
    """The error after each frame on the left axis, the tile cache's memory (dashed) on the
    right, until the cache is full or no pixel asks for more."""
    steps = orbit.get("asm_progressive", [])
    figure, axes = new_figure("asm: refinement over the frames of a still view" if steps else
                              "asm: refinement over the frames of a still view (not run)")
    axes.set_xlabel("frame")
    axes.set_ylabel("differing pixels (%)")
    axes.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    right = axes.twinx()
    right.set_ylabel("tile memory (MB)")
    frames = range(1, len(steps) + 1)
    drew = plot_series(axes, [(f, 100.0 * s["differing_fraction"]) for f, s in zip(frames, steps)],
                       label="differing", color=colour(0))
    drew |= plot_series(right, [(f, s["asm_memory_mb"]) for f, s in zip(frames, steps)],
                        label="memory", color=colour(1), dashed=True)
    finish_axes(axes, drew, right)
    return figure


def figures_of(bench):
    """(file name, figure) for what this bench.json holds."""
    if "orbit" in bench:
        orbit = bench["orbit"]
        return [("fig7_fill.png", orbit_figure(orbit, fill=True)),
                ("fig7_time.png", orbit_figure(orbit, fill=False)),
                ("fig9_slices.png", slices_figure(orbit)),
                ("asm_progressive.png", asm_progressive_figure(orbit))]
    return [("fig8_error.png", error_figure(bench)),
            ("fig11_overdraw.png", overdraw_figure(bench)),
            ("fig12_passes.png", passes_figure(bench))]


def save(figure, path):
    """Through a temporary beside `path`, renamed over it: never a partial file."""
    folder, name = os.path.split(path)
    handle, temporary = tempfile.mkstemp(dir=folder or ".", prefix=f".{name}.")
    try:
        # mkstemp makes the file private; a figure is as readable as any file the user writes.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        with os.fdopen(handle, "wb") as out:
            figure.savefig(out, format="png", dpi=DPI)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def main():
    parser = argparse.ArgumentParser(description="Draws the figures of shadowkit bench.")
    parser.add_argument("bench_json", help="the bench.json that shadowkit bench wrote")
    parser.add_argument("--out", help="folder for the figures (default: the JSON's folder)")
    args = parser.parse_args()
    try:
        with open(args.bench_json, encoding="utf-8") as f:
            bench = json.load(f)
        figures = figures_of(bench)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as error:
        print(f"plot_bench.py: {args.bench_json}: {type(error).__name__}: {error}",
              file=sys.stderr)
        return 1
    out = args.out or os.path.dirname(args.bench_json) or "."
    for name, figure in figures:
        path = os.path.join(out, name)
        try:
            save(figure, path)
        except OSError as error:
            print(f"plot_bench.py: {path}: {error}", file=sys.stderr)
            return 1
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
