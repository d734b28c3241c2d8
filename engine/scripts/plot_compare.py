#!/usr/bin/python3
"""Plot a `dosator compare` of two traces: each quantity of both over the tube position, and A - B.

Usage: plot_compare.py --aligned DIR/aligned.csv --out fig.png [--label-a A] [--label-b B]

aligned.csv is what dosator compare writes: t, z, dipping (1/0), then <quantity>_a, <quantity>_b per
quantity, one row per sample of A, B interpolated onto A's tube positions (nan where A's position lies
outside B's), so this script draws what the program compared and interpolates nothing itself. File names
come as arguments (an argv list, no shell). The PNG is written to --out as it is (the temporary file of
dosator's atomic writer). Any failure is one line, "plot_compare.py: FILE: reason", and exit status 1.
"""
import argparse
import sys


class PlotError(Exception):
    """A failure with the file it concerns."""

    def __init__(self, path, reason):
        super().__init__(f"{path}: {reason}")


def load(path):
    import numpy as np
    try:
        data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    except Exception as e:  # unreadable, ragged rows
        raise PlotError(path, f"{type(e).__name__}: {e}") from e
    names = data.dtype.names or ()
    if not {"t", "z", "dipping"} <= set(names):
        raise PlotError(path, "not an aligned.csv of dosator compare (no t, z, dipping columns)")
    quantities = [n[:-2] for n in names if n.endswith("_a") and n[:-2] + "_b" in names]
    if not quantities:
        raise PlotError(path, "no quantity columns (<name>_a, <name>_b)")
    return np.atleast_1d(data), quantities


def draw(ax, data, name, label_a, label_b):
    z = data["z"] * 1e3
    dip = data["dipping"] == 1
    a, b = data[name + "_a"], data[name + "_b"]
    # Dipping solid, withdrawal dashed, as plot_trace.py and the thesis' figures.
    for mask, style, suffix in ((dip, "-", " (dipping)"), (~dip, "--", " (withdrawal)")):
        ax[0].plot(z[mask], a[mask], style, color="C0", label=label_a + suffix)
        ax[0].plot(z[mask], b[mask], style, color="C1", label=label_b + suffix)
        ax[1].plot(z[mask], (a - b)[mask], style, color="C2")
    ax[0].set_ylabel(name)
    ax[1].set_ylabel(f"{name}: A - B")
    for a_ in ax:
        a_.invert_xaxis()  # the tube moves down from its start height, then back
        a_.grid(alpha=0.3)


def plot(aligned, out, label_a, label_b):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data, quantities = load(aligned)
    height = 2.6 * len(quantities) + 0.6  # 0.6 in for the title
    fig, ax = plt.subplots(len(quantities), 2, figsize=(12, height), squeeze=False)
    for row, name in zip(ax, quantities):
        draw(row, data, name, "A", "B")
    ax[0][0].legend(fontsize=7)
    for a_ in ax[-1]:
        a_.set_xlabel("z: height of the tube's lower edge [mm]")
    fig.suptitle(f"A = {label_a}\nB = {label_b} (at A's tube positions)", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.6 / height))
    try:
        fig.savefig(out, dpi=90, format="png")
    except Exception as e:
        raise PlotError(out, e) from e


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--aligned", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--label-a", default="A")
    ap.add_argument("--label-b", default="B")
    args = ap.parse_args()
    try:
        plot(args.aligned, args.out, args.label_a, args.label_b)
    except PlotError as e:
        print(f"plot_compare.py: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # matplotlib or numpy missing or broken
        print(f"plot_compare.py: {args.aligned}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
