#!/usr/bin/python3
"""The figure of a process study (`dosator study`, validation/studies/README.md), in the thesis' layout
(Figs. 13-22): rho_rel and piston pressure over z_rel and over the absolute tube position (dipping solid,
withdrawal dashed, the end of each run marked 'x'), the chamber mass over time, and the summary over x.

Usage: plot_study.py summary.csv --out REPORT_DIR trace1.h5 [trace2.h5 ...]  (writes study.png)
"""
import argparse
import csv
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(path):
    with h5py.File(path, "r") as f:
        if "trace" not in f:
            raise ValueError(f"{path}: not a dosator trace (no /trace group)")
        return {k: f["trace"][k][()] for k in f["trace"]}


def draw(summary, traces, out):
    rows = list(csv.DictReader(open(summary)))
    keys = [k for k in rows[0] if k not in ("x", "final_mass_mg", "peak_pressure_kPa", "rho_rel_end")]
    fig, ax = plt.subplots(2, 3, figsize=(16, 9))
    for row, path in zip(rows, traces):
        c = load(path)
        k = int(c["z"].argmin())
        label = ", ".join(f"{key.split('.')[-1]} {float(row[key]):.4g}" for key in keys)
        for col, (xname, scale) in enumerate((("z_rel", 1.0), ("z", 1e3))):
            x = c[xname] * scale
            for r, (y, yscale) in enumerate((("rho_rel", 1.0), ("pressure", 1e-3))):
                a = ax[r][col]
                line, = a.plot(x[:k + 1], c[y][:k + 1] * yscale, label=label if r == 0 and col == 0 else None)
                a.plot(x[k:], c[y][k:] * yscale, "--", color=line.get_color())
                a.plot(x[-1], c[y][-1] * yscale, "x", color=line.get_color())
        ax[0][2].plot(c["t"] * 1e3, c["mass"] * 1e6, color=line.get_color())
    xs = [float(r["x"]) for r in rows]
    ax[1][2].plot(xs, [float(r["final_mass_mg"]) for r in rows], "o-")
    ax[0][0].set_ylabel("rho_rel [-] (Eq. 25)")
    ax[1][0].set_ylabel("pressure on the piston [kPa]")
    for r in range(2):
        ax[r][0].set_xlabel("z_rel [-] (Eq. 24)")
        ax[r][1].set_xlabel("tube position z [mm]")
        for col in range(2):
            ax[r][col].invert_xaxis()  # the dosator moves down, then up
    ax[0][2].set_xlabel("t [ms]")
    ax[0][2].set_ylabel("mass in the chamber [mg]")
    ax[1][2].set_xlabel(keys[0] if keys else "x")
    ax[1][2].set_ylabel("final mass [mg]")
    for a in ax.flat:
        a.grid(alpha=0.3)
    ax[0][0].legend(fontsize=7)
    fig.suptitle("dipping: solid, withdrawal: dashed, end of run: x")
    fig.tight_layout()
    tmp = os.path.join(out, f"study.png.tmp.{os.getpid()}.png")
    fig.savefig(tmp, dpi=100)
    os.replace(tmp, os.path.join(out, "study.png"))  # atomic


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("summary")
    p.add_argument("traces", nargs="+")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    try:
        draw(a.summary, a.traces, a.out)
    except (OSError, KeyError, ValueError, IndexError) as e:
        sys.exit(f"plot_study.py: {a.summary}: {e}")


if __name__ == "__main__":
    main()
