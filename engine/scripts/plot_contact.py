#!/usr/bin/python3
"""Plot a `dosator contact` trace: normal force over overlap, and forces/velocities over time.

File names are arguments and only ever opened. Any failure is one line, "plot_contact.py: FILE: reason", and
exit status 1.
"""
import argparse
import csv
import os
import sys


class PlotError(Exception):
    """A failure with the file it concerns."""

    def __init__(self, path, reason):
        super().__init__(f"{path}: {reason}")


def read_columns(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            raise PlotError(path, "no rows")
        return {k: [float(r[k]) for r in rows] for k in rows[0]}
    except PlotError:
        raise
    except Exception as e:
        raise PlotError(path, f"{type(e).__name__}: {e}") from e


def plot(args):
    col = read_columns(args.trace)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t_us = [t * 1e6 for t in col["t"]]
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    ax[0].plot([d * 1e6 for d in col["delta_n"]], [f * 1e6 for f in col["f_n"]], ".-", ms=2, lw=0.8)
    ax[0].set_xlabel("normal overlap delta_n [um]")
    ax[0].set_ylabel("normal contact force f_n [uN]")
    ax[0].set_title("force over overlap")
    ax[1].plot(t_us, [f * 1e6 for f in col["f_n"]], label="f_n")
    ax[1].plot(t_us, [f * 1e6 for f in col["f_t"]], label="f_t (x)")
    ax[1].set_xlabel("t [us]")
    ax[1].set_ylabel("force [uN]")
    ax[1].legend()
    ax[2].plot(t_us, col["v_z"], label="v_z")
    ax[2].plot(t_us, col["v_x"], label="v_x")
    ax[2].set_xlabel("t [us]")
    ax[2].set_ylabel("velocity [m/s]")
    ax[2].legend()
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(args.title)
    fig.tight_layout()
    tmp = args.out + ".tmp.png"
    try:
        fig.savefig(tmp, dpi=110, format="png")
        os.replace(tmp, args.out)
    except Exception as e:
        raise PlotError(args.out, e) from e


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("trace", help="CSV written by dosator contact")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    try:
        plot(args)
    except PlotError as e:
        print(f"plot_contact.py: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # matplotlib missing or broken, a CSV without a column
        print(f"plot_contact.py: {args.trace}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
