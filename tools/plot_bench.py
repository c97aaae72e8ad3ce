#!/usr/bin/python3
"""Draws halfway bench's speed_vs_error.png from its results.csv: mean display-code error
against GPU median time, log scales, one colour per scene and size, the Pareto front drawn.

Usage: /usr/bin/python3 tools/plot_bench.py RESULTS.csv OUT.png
Exit status 3 when matplotlib is missing (halfway bench then warns and goes on without a plot).
"""
import csv
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # headless: no display is needed to write a PNG
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

# log scales cannot show an exact zero: a perfect configuration is drawn at this floor
ERROR_FLOOR = 1e-4


def label(row):
    parts = [row["encoding"]]
    if row["texture_decode"] != "hardware":
        parts.append("decode " + row["texture_decode"])
    if row["specular"] != "blinn-phong":
        parts.append(row["specular"])
    if "lights" in row["sweeps"].split(";"):
        parts.append(row["lights"] + " lights")
    return ", ".join(parts)


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    groups = {}
    for row in rows:
        groups.setdefault((row["scene"], row["width"] + "x" + row["height"]), []).append(row)

    fig, ax = plt.subplots(figsize=(12, 8))
    for (scene, size), group in sorted(groups.items()):
        xs = [float(r["gpu_median_ms"]) for r in group]
        ys = [max(float(r["code_mean"]), ERROR_FLOOR) for r in group]
        points = ax.scatter(xs, ys, s=24, label=f"{scene} {size}")
        front = sorted((x, y) for x, y, r in zip(xs, ys, group) if r["pareto"] == "yes")
        if front:
            ax.step([p[0] for p in front], [p[1] for p in front], where="post",
                    color=points.get_facecolor()[0], linewidth=1.2, alpha=0.8)
        for x, y, r in zip(xs, ys, group):
            ax.annotate(label(r), (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("GPU time per frame, median (ms)")
    ax.set_ylabel(f"mean display-code error against the CPU reference (floor {ERROR_FLOOR:g})")
    ax.set_title("halfway bench: speed against error (lines: Pareto front per scene and size)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    # written beside the target and renamed, so a failed run leaves no half-written PNG
    temp = os.path.join(os.path.dirname(png_path) or ".", ".speed_vs_error.tmp.png")
    fig.savefig(temp, dpi=120)
    os.replace(temp, png_path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_bench.py RESULTS.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
