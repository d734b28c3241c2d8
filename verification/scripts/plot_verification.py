#!/usr/bin/python3
"""Plots of the verification report (thesis Fig. 7-10 style): engine (every step) and reference on one plot.
usage: plot_verification.py DIR   (reads DIR/plots.txt: 'case_id kind' lines, and DIR/<case_id>.csv)"""
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = sys.argv[1]
for line in open(os.path.join(d, "plots.txt")):
    cid, kind = line.split()
    rows = list(csv.DictReader(open(os.path.join(d, cid + ".csv"))))
    col = lambda k, ref=False: [float(r[k]) for r in rows if (r["ref_f_n"] != "" or not ref)]
    t = col("t"); tr = col("t", True)
    if kind == "normal":
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
        ax[0].plot([x * 1e6 for x in col("delta_n")], [x * 1e3 for x in col("f_n")], "-", lw=1.2, label="engine")
        ax[0].plot([x * 1e6 for x in col("ref_delta_n", True)], [x * 1e3 for x in col("ref_f_n", True)], "k:", lw=1.5, label="CVODE")
        ax[0].set_xlabel("overlap [um]"); ax[0].set_ylabel("normal force [mN]"); ax[0].legend()
        ax[1].plot([x * 1e6 for x in t], col("v_z"), "-", lw=1.2, label="engine")
        ax[1].plot([x * 1e6 for x in tr], col("ref_v_z", True), "k:", lw=1.5, label="CVODE")
        ax[1].set_xlabel("t [us]"); ax[1].set_ylabel("v_z [m/s]")
    else:
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
        ax[0].plot([x * 1e6 for x in t], [x * 1e6 for x in col("f_t")], "-", lw=1.2, label="engine")
        ax[0].plot([x * 1e6 for x in tr], [x * 1e6 for x in col("ref_f_t", True)], "k:", lw=1.5, label="CVODE")
        ax[0].set_xlabel("t [us]"); ax[0].set_ylabel("tangential force [uN]"); ax[0].legend()
        ax[1].plot([x * 1e6 for x in t], col("v_x"), "-", lw=1.2, label="v_x engine")
        ax[1].plot([x * 1e6 for x in tr], col("ref_v_x", True), "k:", lw=1.5, label="v_x CVODE")
        ax[1].set_xlabel("t [us]"); ax[1].set_ylabel("v_x [m/s]"); ax[1].legend()
    fig.suptitle(cid, fontsize=10); fig.tight_layout()
    fig.savefig(os.path.join(d, cid + ".png"), dpi=80); plt.close(fig)
