#!/usr/bin/python3
"""The tall-bed box and tiling checks (README.md here, "A tall bed", "Tiled beds"): Table 4 run 4 (h = 10 mm,
d = 1.9 mm) in periodic boxes of several sizes, on beds settled whole or tiled.

Usage: validation/sensitivity/tall_bed.py TRACE... [--plot PNG]

Prints a Markdown table (box, margin from the outer tube wall to its image, tube / box area, particles, how
the bed was made, the chamber mass at 20, 40 and 60 ms, at the bottom of the stroke and at the end) and, with
--plot, draws the chamber mass over time of every trace. A trace may be partial (a run still computing, its
checkpoint's trace): its columns stop where it stops. Needs h5py and matplotlib (python3-h5py,
python3-matplotlib).
"""
import math
import os
import sys

import h5py
import numpy as np

TIMES_MS = (20.0, 40.0, 60.0)


def text(f, key):
    v = f.attrs.get(key, "")
    return v.decode() if isinstance(v, bytes) else str(v)


def made(bed_config):
    """How the bed was made, from its configuration: tiled by box.tiles_x (the suite's tall beds), tiled
    by `dosator tile-bed` (its comment line), or settled whole."""
    lines = [line.split("#")[0].strip() for line in bed_config.splitlines()]
    tiles = [line for line in lines if line.startswith("tiles_x")]
    tiles_y = [line for line in lines if line.startswith("tiles_y")]
    if tiles:
        ny = tiles_y[0].split("=")[1].strip() if tiles_y else "1"
        return "cell tiled %s x %s" % (tiles[0].split("=")[1].strip(), ny)
    for line in bed_config.splitlines():
        if line.startswith("# tiled ") and "dosator tile-bed" in line:
            return "tile-bed " + line.split()[2] + " x " + line.split()[4]
    return "settled whole"


def row(path):
    with h5py.File(path, "r") as f:
        t = f["trace/t"][()] * 1e3
        m = f["trace/mass"][()] * 1e6
        z = f["trace/z"][()]
        box = float(f.attrs["box_x"])
        d = float(f.attrs["inner_diameter"])
        wall = float(f.attrs["wall_thickness"])
        outer = d + 2 * wall
        partial = "partial" in f.attrs or "checkpoint" in path
        steps = int(f.attrs.get("steps", 0))
        r = {
            "file": os.path.basename(path), "box_mm": box * 1e3, "margin_mm": (box - outer) / 2 * 1e3,
            "area": math.pi * outer ** 2 / 4 / box ** 2, "particles": int(f.attrs["particles"]),
            "made": made(text(f, "bed_config")), "t": t, "m": m, "t_end": t[-1],
        }
        for ms in TIMES_MS:
            r[ms] = float(np.interp(ms, t, m)) if t[-1] >= ms else None
        # the bottom of the stroke: the lowest tube position, if the trace has passed it
        i = int(np.argmin(z))
        r["bottom"] = float(m[i]) if i < len(z) - 1 else None
        r["final"] = None if partial or steps == 0 or len(t) < 2 else float(m[-1])
        return r


def cell(v, fmt="%.3f"):
    return "-" if v is None else fmt % v


def main(argv):
    plot = None
    if "--plot" in argv:
        k = argv.index("--plot")
        plot = argv[k + 1]
        argv = argv[:k] + argv[k + 2:]
    if not argv:
        sys.exit(__doc__)
    rows = sorted((row(p) for p in argv), key=lambda r: (r["box_mm"], r["made"]))
    print("| box [mm] | margin [mm] | tube / box area | particles | bed | m(20 ms) | m(40 ms) | m(60 ms) "
          "| bottom [mg] | final [mg] | computed to [ms] | trace |")
    print("|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---|")
    for r in rows:
        print("| %g | %.2f | %.3f | %d | %s | %s | %s | %s | %s | %s | %.1f | `%s` |" % (
            r["box_mm"], r["margin_mm"], r["area"], r["particles"], r["made"], cell(r[20.0]), cell(r[40.0]),
            cell(r[60.0]), cell(r["bottom"]), cell(r["final"]), r["t_end"], r["file"]))
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for r in rows:
            ax.plot(r["t"], r["m"], label="%g mm box, %s (%d particles)" % (r["box_mm"], r["made"],
                                                                           r["particles"]))
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("chamber mass [mg]")
        ax.set_title("Table 4 run 4 (h = 10 mm, d = 1.9 mm): box and tiling")
        ax.axhline(10.4, color="k", lw=0.8, ls=":", label="experiment 10.4 mg")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        tmp = plot + ".tmp.png"
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, plot)


if __name__ == "__main__":
    main(sys.argv[1:])
