#!/usr/bin/python3
"""Draws halfway bench's speed_vs_error.png from its results.csv.

One speed-against-error panel per scene and size (GPU median time against mean display-code
error; times at different sizes are not comparable), labels only on the Pareto front (the rest
by colour and marker, see the legend), exact configurations (max code error 0) on a row of
their own below the log-scaled error axis. The sweeps that change the work rather than the
encoding (image size, light count) get panels of GPU time against pixels and lights.

Usage: /usr/bin/python3 tools/plot_bench.py RESULTS.csv OUT.png
Exit status 3 when matplotlib is missing (halfway bench then warns and goes on without a plot).
"""
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # headless: no display is needed to write a PNG
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    from matplotlib.lines import Line2D
except ImportError:
    sys.exit(3)

# Colour: how the output is encoded (and, for compute, from which intermediate).
FAMILIES = [
    ("off", "off (no encoding)", "#222222"),
    ("srgb", "srgb framebuffer", "#1f77b4"),
    ("shader", "shader", "#ff7f0e"),
    ("compute/rgba16f", "compute from rgba16f", "#2ca02c"),
    ("compute/rgba32f", "compute from rgba32f", "#d62728"),
    ("compute/rgba8", "compute from rgba8", "#9467bd"),
    ("twice", "twice: shader, then srgb framebuffer", "#e377c2"),
    ("other", "srgb with another axis changed", "#8c8c8c"),
]
# Marker: the transfer curve of shader and compute; the changed axis of the other sweeps.
MARKERS = [
    ("srgb", "o", "curve srgb (and off, srgb framebuffer)"),
    ("power", "s", "curve power"),
    ("srgb-sqrt", "^", "curve srgb-sqrt"),
    ("srgb-poly", "D", "curve srgb-poly"),
    ("srgb-near", "v", "curve srgb-near"),
    ("decode", "X", "texture decode shader / none / twice"),
    ("after-filter", "*", "texture decode after-filter"),
    ("specular", "P", "specular phong"),
]
WORK_SWEEPS = {"size", "lights", "shader-lights"}  # change the work, not the encoding: their own panels
LABEL_POINTS = 8  # font size of the Pareto labels


def place_labels(ax, points):
    """Labels the points (x, y, text) up and to the right, each with a leader line, moving a
    label up or down in steps until its box (estimated from the text's length) overlaps no
    label placed before it. Call after the axis limits are final."""
    placed = []
    to_points = 72.0 / ax.figure.dpi
    frame = [v * to_points for v in ax.get_window_extent().extents]  # x0, y0, x1, y1
    offsets = [(14, dy) for dy in (16, 34, 52, -28, -46, 70, -64, 88)]
    for x, y, text in sorted(points, key=lambda p: p[0]):
        px, py = (v * to_points for v in ax.transData.transform((x, y)))
        width, height = 0.62 * LABEL_POINTS * len(text) + 6, LABEL_POINTS + 8

        def box(offset):
            dx, dy = offset
            return (px + dx, py + dy - 2, px + dx + width, py + dy + height)

        def free(b):
            return not any(b[0] < o[2] and o[0] < b[2] and b[1] < o[3] and o[1] < b[3]
                           for o in placed)

        def inside(b):
            return frame[0] <= b[0] and b[2] <= frame[2] and frame[1] <= b[1] and b[3] <= frame[3]

        offset = next((o for o in offsets if free(box(o)) and inside(box(o))),
                      next((o for o in offsets if free(box(o))), offsets[0]))
        placed.append(box(offset))
        ax.annotate(text, (x, y), xytext=offset, textcoords="offset points",
                    fontsize=LABEL_POINTS,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="#999999", lw=0.5),
                    arrowprops=dict(arrowstyle="-", color="#777777", lw=0.6), zorder=4)


def sweeps(row):
    return set(row["sweeps"].split(";"))


def changed_axis(row):
    """'after-filter', 'decode' or 'specular' when the row differs from the default there, else
    None."""
    if row["texture_decode"] == "after-filter":
        return "after-filter"
    if row["texture_decode"] != "hardware":
        return "decode"
    if row["specular"] != "blinn-phong":
        return "specular"
    return None


def family(row):
    if changed_axis(row):
        return "other"
    encoding = row["encoding"]
    if encoding.startswith("compute/"):
        return "/".join(encoding.split("/")[:2])
    return encoding.split("/")[0]


def marker(row):
    axis = changed_axis(row)
    if axis:
        return axis
    curve = row["encoding"].split("/")[-1] if "/" in row["encoding"] else "srgb"
    return "power" if curve.startswith("power") else curve


def label(row):
    parts = [row["encoding"]]
    if row["texture_decode"] != "hardware":
        parts.append("decode " + row["texture_decode"])
    if row["specular"] != "blinn-phong":
        parts.append(row["specular"])
    return ", ".join(parts)


def size_of(row):
    return row["width"] + "x" + row["height"]


def pixels(row):
    return int(row["width"]) * int(row["height"])


def speed_panel(ax, title, group):
    """GPU time against mean code error; exact rows below the log axis."""
    colours = {key: colour for key, _, colour in FAMILIES}
    shapes = {key: shape for key, shape, _ in MARKERS}
    errors = [float(r["code_mean"]) for r in group if int(r["code_max"]) > 0]
    low = min([e for e in errors if e > 0], default=1e-3)
    high = max(errors, default=1.0)
    # The axis spans the non-zero errors; "exact" sits one and a half decades below them.
    bottom = 10 ** (math.floor(math.log10(low)) - 0.3)
    exact_y = bottom / 10 ** 1.2
    floor = exact_y / 10 ** 0.5

    def y_of(row):
        if int(row["code_max"]) == 0:
            return exact_y
        return max(float(row["code_mean"]), bottom)  # a mean of 0 with max 1 cannot be

    for row in group:
        over = int(row["code_max"]) > 1
        ax.scatter(float(row["gpu_median_ms"]), y_of(row), s=46, marker=shapes[marker(row)],
                   facecolors="none" if over else colours[family(row)],
                   edgecolors=colours[family(row)], linewidths=1.2, zorder=3)
    # One front per target image (the CSV's target column): rows aiming at different images
    # (off, decode none, sRGB) do not compete, so each gets its own step line.
    front = sorted(((float(r["gpu_median_ms"]), y_of(r), r) for r in group
                    if r["pareto"] == "yes"), key=lambda p: p[0])
    for target in sorted({p[2]["target"] for p in front}):
        points = [p for p in front if p[2]["target"] == target]
        if len(points) > 1:
            ax.step([p[0] for p in points], [p[1] for p in points], where="post",
                    color="#444444", linewidth=1.0, alpha=0.7, zorder=2)

    ax.set_yscale("log")
    ax.set_ylim(floor, high * 6)  # headroom for the labels
    ax.axhspan(floor, bottom / 10 ** 0.5, color="#f2f2f2", zorder=0)
    ax.axhline(bottom / 10 ** 0.5, color="#999999", linewidth=0.8, linestyle="--")
    ticks = [t for t in ax.get_yticks() if bottom <= t <= high * 6]
    ax.set_yticks([exact_y] + ticks)
    ax.set_yticklabels(["exact\n(max 0)"] + [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    times = [float(r["gpu_median_ms"]) for r in group]
    pad = 0.08 * (max(times) - min(times) or 1.0)
    ax.set_xlim(min(times) - pad, max(times) + 3 * pad)  # room for the labels on the right
    ax.set_xlabel("GPU time per frame, median (ms)")
    ax.set_ylabel("mean display-code error (log)")
    ax.set_title(title, fontsize=11)
    ax.grid(True, which="major", alpha=0.3)
    return [(p[0], p[1], label(p[2])) for p in front]


def work_panel(ax, title, xlabel, series, log_x):
    """GPU time against the amount of work (pixels or lights), one line per scene."""
    for name, points in sorted(series.items()):
        points.sort()
        line, = ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=name)
        for x, y, text in points:
            ax.annotate(text, (x, y), xytext=(5, -12), textcoords="offset points", fontsize=8,
                        color=line.get_color())
    if log_x:
        ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in ([ax.xaxis] if log_x else []) + [ax.yaxis]:
        axis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel(xlabel)
    ax.set_ylabel("GPU time per frame, median (ms)")
    ax.set_title(title, fontsize=11)
    ax.grid(True, which="both", alpha=0.3)
    if len(series) > 1:
        ax.legend(fontsize=8)


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    groups = {}
    for row in rows:
        if sweeps(row) <= WORK_SWEEPS:
            continue  # only a size or light-count point: drawn in the work panels
        groups.setdefault((row["scene"], pixels(row), size_of(row)), []).append(row)
    by_pixels = {}
    by_lights = {}
    for row in rows:
        if "size" in sweeps(row):
            by_pixels.setdefault(row["scene"], []).append(
                (pixels(row) / 1e6, float(row["gpu_median_ms"]), size_of(row)))
        if "lights" in sweeps(row):
            by_lights.setdefault(row["scene"] + " " + size_of(row), []).append(
                (int(row["lights"]), float(row["gpu_median_ms"]), row["lights"]))
    panels = [("speed", key) for key in sorted(groups)]
    if by_pixels:
        panels.append(("pixels", None))
    if by_lights:
        panels.append(("lights", None))
    if not panels:
        sys.exit("plot_bench.py: " + csv_path + " has no rows")

    columns = 2 if len(panels) > 1 else 1
    rows_of_panels = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows_of_panels, columns, figsize=(7.5 * columns, 5.6 * rows_of_panels),
                             squeeze=False)
    fronts = []
    for ax, (kind, key) in zip(axes.flat, panels):
        if kind == "speed":
            scene, _, size = key
            fronts.append((ax, speed_panel(ax, f"{scene} at {size}: speed against error",
                                           groups[key])))
        elif kind == "pixels":
            work_panel(ax, "image size sweep (default configuration)", "megapixels", by_pixels,
                       True)
        else:
            work_panel(ax, "light count sweep (default configuration)", "lights", by_lights,
                       False)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")

    handles = [Line2D([], [], linestyle="", marker="s", markersize=9, color=colour, label=text)
               for key, text, colour in FAMILIES
               if any(family(r) == key for g in groups.values() for r in g)]
    handles += [Line2D([], [], linestyle="", marker=shape, markersize=8, color="#555555",
                       markerfacecolor="#555555", label=text)
                for key, shape, text in MARKERS
                if any(marker(r) == key for g in groups.values() for r in g)]
    handles.append(Line2D([], [], linestyle="", marker="o", markersize=8, color="#555555",
                          markerfacecolor="none", label="hollow: max error over 1 code"))
    handles.append(Line2D([], [], color="#444444", label="Pareto front per target image"))
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle("halfway bench: GPU time against error, per scene and size", fontsize=13)
    legend_rows = (len(handles) + 3) // 4
    fig.tight_layout(rect=(0, 0.035 * legend_rows / rows_of_panels + 0.01, 1, 0.97))
    for ax, front in fronts:  # once the layout is final: the labels are placed in points
        place_labels(ax, front)
    # written beside the target and renamed, so a failed run leaves no half-written PNG
    temp = os.path.join(os.path.dirname(png_path) or ".", ".speed_vs_error.tmp.png")
    fig.savefig(temp, dpi=110)
    os.replace(temp, png_path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_bench.py RESULTS.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
