#!/usr/bin/python3
"""Plot dosator traces like the thesis' Fig. 13-22: relative density rho_rel and pressure over z_rel.

Usage: plot_trace.py --out fig.png [--] trace1.h5 [trace2.h5 ...]

File names come as arguments (dosator plot passes an argv list, no shell) and are only ever opened. The PNG
is written to --out as it is (format png whatever the name ends in): dosator plot gives the temporary file of
its atomic writer. Any failure is one line, "plot_trace.py: FILE: reason", and exit status 1.
"""
import argparse
import os
import sys


class PlotError(Exception):
    """A failure with the file it concerns."""

    def __init__(self, path, reason):
        super().__init__(f"{path}: {reason}")


def load(path):
    import h5py
    with h5py.File(path, "r") as f:
        if "trace" not in f:
            raise PlotError(path, "not a dosator trace (no /trace group)")
        cols = {k: f["trace"][k][()] for k in f["trace"]}
        attrs = {k: f.attrs[k] for k in f.attrs}
    return cols, attrs


def label(path, attrs):
    parts = [os.path.basename(path)]
    for key, fmt in (("machine_speed", "{:.0f} cph"), ("inner_diameter", "d {:.1f} mm"),
                     ("chamber_length", "cl {:.1f} mm"), ("bed_height", "h {:.1f} mm")):
        if key in attrs:
            v = float(attrs[key])
            parts.append(fmt.format(v * 1e3 if key != "machine_speed" else v))
    return ", ".join(parts)


def add_trace(ax, path):
    c, a = load(path)
    z = c["z_rel"]
    t = c["t"]
    # Dipping (z decreasing) solid, withdrawal dashed, as one reads the thesis' figures.
    k = int(z.argmin())
    lab = label(path, a)
    line, = ax[0].plot(z[:k + 1], c["rho_rel"][:k + 1], label=lab)
    ax[0].plot(z[k:], c["rho_rel"][k:], "--", color=line.get_color())
    ax[1].plot(z[:k + 1], c["pressure"][:k + 1] / 1e3, color=line.get_color())
    ax[1].plot(z[k:], c["pressure"][k:] / 1e3, "--", color=line.get_color())
    ax[2].plot(t * 1e3, c["mass"] * 1e6, color=line.get_color())


def plot(traces, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for path in traces:
        try:
            add_trace(ax, path)
        except PlotError:
            raise
        except Exception as e:  # h5py's errors, a trace without a column: name the file
            raise PlotError(path, f"{type(e).__name__}: {e}") from e
    ax[0].set_xlabel("z_rel = (z - z_e)/(h - z_e) [-]  (Eq. 24)")
    ax[0].set_ylabel("rho_rel [-]  (Eq. 25)")
    ax[1].set_xlabel("z_rel [-]")
    ax[1].set_ylabel("pressure on the piston [kPa]")
    ax[2].set_xlabel("t [ms]")
    ax[2].set_ylabel("mass in the chamber [mg]")
    for a_ in ax[:2]:
        a_.invert_xaxis()  # the dosator moves from z_rel > 1 down to 0
    for a_ in ax:
        a_.grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    fig.suptitle("dipping: solid, withdrawal: dashed")
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=110, format="png")
    except Exception as e:
        raise PlotError(out, e) from e


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("traces", nargs="+")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        plot(args.traces, args.out)
    except PlotError as e:
        print(f"plot_trace.py: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # matplotlib missing or broken
        print(f"plot_trace.py: {' '.join(args.traces)}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
