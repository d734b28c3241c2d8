#!/usr/bin/python3
"""Pareto charts of the effects of a calibration study (`dosator calibrate`, validation/calibration/README.md).

Usage: plot_effects.py effects.csv --out REPORT_DIR   (writes pareto_<response>.png per response)
"""
import argparse
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_effects(path):
    by_response = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            name = f'{row["term"]}: {row["keys"]}'
            by_response.setdefault(row["response"], []).append((name, float(row["effect"])))
    return by_response


def pareto(response, effects, out):
    effects = sorted(effects, key=lambda e: abs(e[1]))
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(effects) + 1.2))
    colours = ["tab:red" if v < 0 else "tab:blue" for _, v in effects]
    ax.barh([t for t, _ in effects], [abs(v) for _, v in effects], color=colours)
    ax.set_xlabel(f"|effect| on {response} (blue: raises it, red: lowers it)")
    ax.set_title(f"{response}: effects, high - low level")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("effects")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    try:
        for response, effects in read_effects(a.effects).items():
            target = os.path.join(a.out, f"pareto_{response}.png")
            tmp = target + f".tmp.{os.getpid()}.png"
            pareto(response, effects, tmp)
            os.replace(tmp, target)  # atomic, like every output of dosator
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_effects.py: {a.effects}: {e}")


if __name__ == "__main__":
    main()
