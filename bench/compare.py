#!/usr/bin/python3
"""Compare two Google Benchmark JSON files (bench/run.sh output): time ratio per benchmark.

    bench/compare.py BASE.json NEW.json

For each benchmark in both files it prints the real time of BASE and NEW (the median aggregate when the
run has repetitions, else the single run, else the median of the plain runs), NEW/BASE and the speed-up
BASE/NEW, and the same ratio for the particle_steps/s counter when present. Stdlib only.
"""
import json
import statistics
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load(path):
    with open(path) as f:
        data = json.load(f)
    medians, plain = {}, {}
    for b in data.get("benchmarks", []):
        if b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        t = b["real_time"] * UNIT[b.get("time_unit", "ns")]
        rate = b.get("particle_steps/s")
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = (t, rate)
        else:
            plain.setdefault(name, []).append((t, rate))
    out = {}
    for name, runs in plain.items():
        times = [r[0] for r in runs]
        rates = [r[1] for r in runs if r[1] is not None]
        out[name] = (statistics.median(times), statistics.median(rates) if rates else None)
    out.update(medians)
    return out, data.get("context", {})


def fmt_time(t):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if t >= scale:
            return f"{t / scale:8.3f} {unit}"
    return f"{t / 1e-9:8.1f} ns"


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    base, base_ctx = load(argv[1])
    new, new_ctx = load(argv[2])
    for label, ctx in (("base", base_ctx), ("new", new_ctx)):
        print(f"# {label}: {ctx.get('date', '?')} on {ctx.get('host_name', '?')}, "
              f"{ctx.get('num_cpus', '?')} cpus, load {ctx.get('load_avg', '?')}")
    names = [n for n in base if n in new]
    if not names:
        print("no common benchmarks", file=sys.stderr)
        return 1
    width = max(len(n) for n in names)
    print(f"{'benchmark':<{width}}  {'base':>11}  {'new':>11}  {'new/base':>8}  {'speed-up':>8}  {'p-steps/s ratio':>15}")
    for n in names:
        (tb, rb), (tn, rn) = base[n], new[n]
        rate = f"{rn / rb:15.3f}" if rb and rn else f"{'-':>15}"
        print(f"{n:<{width}}  {fmt_time(tb)}  {fmt_time(tn)}  {tn / tb:8.3f}  {tb / tn:8.3f}  {rate}")
    only = sorted(set(base) ^ set(new))
    if only:
        print("# only in one file: " + ", ".join(only))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
