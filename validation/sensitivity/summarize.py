#!/usr/bin/python3
"""Tabulate the sensitivity studies of validation/sensitivity/run.sh (README.md there).

Usage: validation/sensitivity/summarize.py WORK [--full FULL_WORK] [--plot PNG] [--plot-mass PNG]

Reads every finished bed (bed_*.h5) and dosing trace (run*.h5 with a .done marker or complete steps) in
WORK, and the full suite's h = 5 mm beds and runs 1 and 8 in FULL_WORK (default /work/runs/full2), and prints
Markdown tables:
bulk density per bed (model, v_set, box) and final (dosed) mass per run with the differences the studies
ask about. --plot writes bulk density over v_set for both models; --plot-mass the chamber mass over time of
every complete run-1 and run-8 trace (where the runs part). Needs h5py (python3-h5py).
"""
import glob
import math
import os
import re
import sys

import h5py
import numpy as np

TABLE4_RUN = {19: 1, 34: 8}  # inner diameter [0.1 mm] -> the Table 4 run (2500 cph, cl 2.5, h 5) studied
THESIS_DENSITY = {"luding": (0.8, 819.1), "hertz": (0.6, 807.6)}  # thesis 3.2.3: v_set, kg/m^3


def attr(f, key, default=None):
    v = f.attrs.get(key, default)
    if isinstance(v, bytes):
        v = v.decode()
    return v


def overrides(config):
    """The --set overrides recorded in a stored configuration ('# --set key=value' lines)."""
    return dict(re.findall(r"^# --set ([\w.]+)=(\S+)", config or "", re.M))


def bed_row(path):
    with h5py.File(path, "r") as f:
        cfg = attr(f, "config", "")
        sets = overrides(cfg)
        model = attr(f, "model")
        bo = sets.get("hertz.bond_number")
        label = model + (f" (Bo = {bo})" if bo is not None else "")
        insertion = sets.get("bed.insertion_solid_fraction",
                             (re.findall(r"^insertion_solid_fraction\s*=\s*(\S+)", cfg, re.M) or ["0.33"])[-1])
        return {
            "file": os.path.basename(path), "model": label, "v_set": float(attr(f, "settling_velocity")),
            "insertion": float(insertion),
            "box_mm": float(attr(f, "box_x")) * 1e3, "particles": int(f["particles"].attrs["count"]),
            "bulk_density": float(attr(f, "bulk_density")), "solid_fraction": float(attr(f, "solid_fraction")),
            "settle_ms": float(attr(f, "time")) * 1e3,
        }


def run_row(path):
    with h5py.File(path, "r") as f:
        t = f["trace/t"][()]
        mass = f["trace/mass"][()]
        z = f["trace/z"][()]
        steps = int(attr(f, "steps"))
        dt = float(attr(f, "dt"))
        complete = len(t) > 0 and t[-1] >= (steps - 0.5) * dt
        sets = overrides(attr(f, "config", ""))
        mu_d = sets.get("luding.mu_d", re.findall(r"^mu_d\s*=\s*(\S+)", attr(f, "config", ""), re.M)[-1])
        bottom = int(np.argmin(z))
        return {
            "t": t, "mass": mass,
            "file": os.path.basename(path), "box_mm": float(attr(f, "box_x")) * 1e3, "dt": dt,
            "mu_d": float(mu_d), "particles": int(attr(f, "particles")), "complete": complete,
            "t_ms": t[-1] * 1e3 if len(t) else 0.0, "final_mg": mass[-1] * 1e6 if len(mass) else float("nan"),
            "bottom_mg": mass[bottom] * 1e6, "wall_min": float(attr(f, "wall_seconds", 0.0)) / 60,
            "threads": int(attr(f, "threads", 0)), "seed": int(attr(f, "seed", 0)),
            "run": TABLE4_RUN.get(round(float(attr(f, "inner_diameter")) * 1e4), 0),
            # cross-section of the tube (outer wall) over the box area: the share of the bed it displaces
            "tube_share": math.pi * (0.5 * float(attr(f, "inner_diameter")) + float(attr(f, "wall_thickness"))) ** 2
            / (float(attr(f, "box_x")) * float(attr(f, "box_y"))),
        }


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path, dpi):
    """Write the figure to a temporary file, then rename: no half-written plot."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)
    print(f"\nplot: {path}")


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    work = argv[1]
    full = argv[argv.index("--full") + 1] if "--full" in argv else "/work/runs/full2"
    plot = argv[argv.index("--plot") + 1] if "--plot" in argv else None
    plot_mass = argv[argv.index("--plot-mass") + 1] if "--plot-mass" in argv else None
    beds = [bed_row(p) for p in sorted(glob.glob(os.path.join(work, "bed_*.h5")) +
                                       glob.glob(os.path.join(full, "beds", "bed_*_h5*.h5")))
            if not p.endswith(".checkpoint.h5")]
    runs = [run_row(p) for p in sorted(glob.glob(os.path.join(work, "run*.h5")))
            if not p.endswith(".checkpoint.h5")]
    for p in sorted(glob.glob(os.path.join(full, "traces", "run0[18]_luding.h5"))):
        r = run_row(p)
        r["file"] = "suite: " + r["file"]
        runs.append(r)

    print("## Bulk density of the h = 5 mm bed\n")
    print("| bed | model | v_set [m/s] | insertion solid fraction | box [mm] | particles | settled after [ms] "
          "| bulk density [kg/m^3] | solid fraction | vs thesis |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for b in sorted(beds, key=lambda b: (b["model"], b["insertion"], b["v_set"], b["box_mm"])):
        ref = THESIS_DENSITY.get(b["model"])
        vs = f"{100 * (b['bulk_density'] / ref[1] - 1):+.1f} % (thesis {ref[1]} at {ref[0]})" \
            if ref and abs(ref[0] - b["v_set"]) < 1e-9 else ""
        print(f"| {b['file']} | {b['model']} | {b['v_set']:.1f} | {b['insertion']:.2f} | {b['box_mm']:.1f} | {b['particles']:,} | "
              f"{b['settle_ms']:.1f} | {b['bulk_density']:.1f} | {b['solid_fraction']:.3f} | {vs} |")

    titles = {1: "Run 1 (Table 4: 2500 cph, d 1.9 mm, cl 2.5 mm, h 5 mm; experiment 6.0 mg)",
              8: "Run 8 (Table 4: 2500 cph, d 3.4 mm, cl 2.5 mm, h 5 mm; experiment 19.9 mg)"}
    for run, title in titles.items():
        print(f"\n## {title}\n")
        print("| trace | box [mm] | tube / box area | bed seed | dt [s] | mu_d | particles | complete "
              "| final mass [mg] | mass at the bottom [mg] | wall [min] | threads |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in sorted((r for r in runs if r["run"] == run), key=lambda r: (-r["box_mm"], r["dt"], r["file"])):
            done = "yes" if r["complete"] else f"no (t = {r['t_ms']:.1f} ms)"
            print(f"| {r['file']} | {r['box_mm']:.1f} | {r['tube_share']:.3f} | {r['seed']} | {r['dt']:.0e} | {r['mu_d']} | "
                  f"{r['particles']:,} | {done} | {r['final_mg']:.3f} | {r['bottom_mg']:.3f} | {r['wall_min']:.1f} | {r['threads']} |")

    def matches(r, run, box, dt, mu_d):
        return r["run"] == run and r["complete"] and abs(r["box_mm"] - box) < 1e-6 and abs(r["dt"] - dt) < 1e-12 \
            and abs(r["mu_d"] - mu_d) < 1e-9

    def find(run, box, dt, mu_d, seed=8):
        return next((r for r in runs if matches(r, run, box, dt, mu_d) and r["seed"] == seed), None)

    seeds = [r for r in runs if matches(r, 1, 4.5, 2e-7, 0.3)]
    if len(seeds) >= 2:
        print("\n## Bed-to-bed scatter (run 1, box 4.5 mm, dt 2e-7, mu_d 0.3; one bed per seed)\n")
        for key, what in (("final_mg", "final"), ("bottom_mg", "at the bottom")):
            v = np.array([r[key] for r in seeds])
            print(f"- {what}: seeds {', '.join(str(r['seed']) for r in seeds)}: "
                  f"{', '.join(f'{x:.3f}' for x in v)} mg; mean {v.mean():.3f} mg, sample standard deviation "
                  f"{v.std(ddof=1):.3f} mg ({100 * v.std(ddof=1) / v.mean():.2f} %), range "
                  f"{100 * (v.max() - v.min()) / v.mean():.2f} %")
        # The 6 mm bed (same run, dt 2e-7) is one more realisation: the box does not move the mass at that
        # scale (runs 1 and 8, README "Box"), so it joins the scatter estimate.
        six = find(1, 6.0, 2e-7, 0.3)
        if six:
            v = np.array([r["bottom_mg"] for r in seeds] + [six["bottom_mg"]])
            print(f"- at the bottom, with the 6 mm bed: {len(v)} beds, sample standard deviation "
                  f"{100 * v.std(ddof=1) / v.mean():.2f} %; the 6 mm bed is "
                  f"{100 * (six['bottom_mg'] / v[:-1].mean() - 1):+.2f} % on the mean of the others")

    print("\n## Differences\n")
    for what, a, b in [("run 1: box 4.5 mm vs 6 mm (dt 1e-7, mu_d 0.3)", (1, 4.5, 1e-7, 0.3), (1, 6.0, 1e-7, 0.3)),
                       ("run 1: dt 2e-7 vs 1e-7 (box 4.5 mm, mu_d 0.3)", (1, 4.5, 2e-7, 0.3), (1, 4.5, 1e-7, 0.3)),
                       ("run 1: mu_d 0.24 vs 0.3 (box 4.5 mm, dt 2e-7)", (1, 4.5, 2e-7, 0.24), (1, 4.5, 2e-7, 0.3)),
                       ("run 1: bed seed 9 vs 8 (box 4.5 mm, dt 2e-7, mu_d 0.3)", (1, 4.5, 2e-7, 0.3, 9), (1, 4.5, 2e-7, 0.3)),
                       ("run 1: box 3.5 mm vs 4.5 mm (dt 2e-7, mu_d 0.3)", (1, 3.5, 2e-7, 0.3), (1, 4.5, 2e-7, 0.3)),
                       ("run 1: box 6 mm (dt 1e-7) vs 8 mm (dt 2e-7)", (1, 6.0, 1e-7, 0.3), (1, 8.0, 2e-7, 0.3)),
                       ("run 1: box 4.5 mm vs 8 mm (dt 2e-7)", (1, 4.5, 2e-7, 0.3), (1, 8.0, 2e-7, 0.3)),
                       ("run 1: the 6 mm bed at dt 2e-7 vs 1e-7", (1, 6.0, 2e-7, 0.3), (1, 6.0, 1e-7, 0.3)),
                       ("run 1: box 6 mm vs 8 mm (dt 2e-7)", (1, 6.0, 2e-7, 0.3), (1, 8.0, 2e-7, 0.3)),
                       ("run 8: box 6 mm (dt 1e-7) vs 9.5 mm (dt 2e-7)", (8, 6.0, 1e-7, 0.3), (8, 9.5, 2e-7, 0.3)),
                       ("run 8: box 8 mm vs 9.5 mm (dt 2e-7)", (8, 8.0, 2e-7, 0.3), (8, 9.5, 2e-7, 0.3)),
                       ("run 8: box 6 mm (dt 1e-7) vs 8 mm (dt 2e-7)", (8, 6.0, 1e-7, 0.3), (8, 8.0, 2e-7, 0.3))]:
        ra, rb = find(*a), find(*b)
        if ra and rb:
            print(f"- {what}: final {ra['final_mg']:.3f} vs {rb['final_mg']:.3f} mg, "
                  f"{100 * (ra['final_mg'] / rb['final_mg'] - 1):+.2f} %; at the bottom {ra['bottom_mg']:.3f} vs "
                  f"{rb['bottom_mg']:.3f} mg, {100 * (ra['bottom_mg'] / rb['bottom_mg'] - 1):+.2f} %")
        else:
            print(f"- {what}: not (yet) available")

    if plot_mass:
        fig, axes = pyplot().subplots(1, 2, figsize=(11, 4))
        for ax, run in zip(axes, (1, 8)):
            for r in sorted((r for r in runs if r["run"] == run and r["complete"] and abs(r["mu_d"] - 0.3) < 1e-9),
                            key=lambda r: (r["box_mm"], r["seed"], r["dt"])):
                label = f"box {r['box_mm']:g} mm, seed {r['seed']}, dt {r['dt']:.0e}"
                late = r["t"] >= 15e-3
                ax.plot(r["t"][late] * 1e3, r["mass"][late] * 1e6, lw=1, label=label + (" (suite)" if "suite" in r["file"] else ""))
            ax.set_xlim(15.0, 95.0)  # after the entry into the bed: where the runs part
            ax.autoscale(axis="y")
            ax.set_title(titles[run].split(";")[0] + ")", fontsize=9)
            ax.set_xlabel("t [ms]")
            ax.set_ylabel("mass in the chamber [mg]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        save(fig, plot_mass, 110)

    if plot:
        fig, ax = pyplot().subplots(figsize=(8.5, 4))
        models = sorted({b["model"] for b in beds}, key=lambda m: (not m.startswith("luding"), m))
        for model, marker in zip(models, "osv^D<>"):
            pts = sorted((b["v_set"], b["bulk_density"]) for b in beds
                         if b["model"] == model and b["box_mm"] < 3 and b["insertion"] > 0.3)
            color = None
            if pts:
                (line,) = ax.plot(*zip(*pts), marker=marker, label=f"{model}, 2 x 2 mm box")
                color = line.get_color()
            dilute = sorted((b["v_set"], b["bulk_density"]) for b in beds
                            if b["model"] == model and b["insertion"] < 0.3)
            if dilute:
                ax.plot(*zip(*dilute), marker=marker, ls=":", color=color,
                        label=f"{model}, inserted at solid fraction 0.1-0.2")
            big = [(b["v_set"], b["bulk_density"]) for b in beds if b["model"] == model and b["box_mm"] > 4]
            if big:
                ax.plot(*zip(*big), marker=marker, ls="none", mfc="none", ms=11, color=color,
                        label=f"{model}, 3.5-9.5 mm boxes")
        # Thesis Section 4.5 / Fig. 22 (Luding): 790 -> 832 kg/m^3 for v_set 0.6 -> 1.0 m/s.
        ax.plot([0.6, 1.0], [790.0, 832.0], "k--", lw=1, label="thesis Fig. 22 (Luding), end points")
        for model, (v, rho) in THESIS_DENSITY.items():
            ax.plot([v], [rho], "k*", ms=10)
            ax.annotate(f"thesis {model}", (v, rho), textcoords="offset points", xytext=(6, -10), fontsize=8)
        ax.set_xlabel("settling velocity v_set [m/s]")
        ax.set_ylabel("bulk density [kg/m^3]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
        fig.tight_layout()
        save(fig, plot, 120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
