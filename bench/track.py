#!/usr/bin/python3
"""Appends the medians of a Google Benchmark JSON to bench/history.csv and draws bench/history.png
(bench/track.sh runs it; one row per benchmark and measurement)."""
import argparse
import csv
import datetime
import json
import os
import sys

FIELDS = ["measured_utc", "revision", "revision_date", "benchmark", "median_ms", "particle_steps_per_s",
          "machine", "compiler", "load", "note"]


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = []
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        ms = b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        n = int(b["run_name"].split("N:")[1].split("/")[0]) if "N:" in b["run_name"] else 0
        rate = n / (ms * 1e-3) if n and b["run_name"].startswith("BM_Step") else ""
        out.append((b["run_name"], ms, rate))
    return out


def append(history, rows, a):
    new = not os.path.exists(history)
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    tmp = history + f".tmp.{os.getpid()}"
    old = open(history).read() if not new else ""
    with open(tmp, "w", newline="") as f:
        f.write(old)
        w = csv.writer(f)
        if new:
            w.writerow(FIELDS)
        for name, ms, rate in rows:
            w.writerow([now, a.revision, a.revision_date, name, f"{ms:.4f}", f"{rate:.4g}" if rate else "",
                        a.machine, a.compiler, a.load, a.note])
    os.replace(tmp, history)  # atomic


def plot(history, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = list(csv.DictReader(open(history)))
    series = {}
    for r in rows:
        series.setdefault(r["benchmark"], []).append(r)
    fig, ax = plt.subplots(figsize=(9, 5))
    for name, rs in sorted(series.items()):
        ax.plot(range(len(rs)), [float(r["median_ms"]) for r in rs], "o-", label=name)
        ax.set_xticks(range(len(rs)))
        ax.set_xticklabels([r["revision"] for r in rs], rotation=45, fontsize=7)
    ax.set_ylabel("median time per iteration [ms]")
    ax.set_yscale("log")
    ax.set_title("dosator benchmarks over revisions (bench/history.csv)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    tmp = png + f".tmp.{os.getpid()}.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, png)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("json")
    p.add_argument("history")
    p.add_argument("png")
    for k in ("revision", "revision-date", "machine", "compiler", "load", "note"):
        p.add_argument("--" + k, default="")
    a = p.parse_args()
    rows = medians(a.json)
    if not rows:
        sys.exit(f"track.py: {a.json}: no median aggregates (filter matched nothing?)")
    append(a.history, rows, a)
    plot(a.history, a.png)
    for name, ms, rate in rows:
        print(f"{name:60s} {ms:10.3f} ms" + (f"  {rate / 1e6:6.2f} M particle-steps/s" if rate else ""))


if __name__ == "__main__":
    main()
