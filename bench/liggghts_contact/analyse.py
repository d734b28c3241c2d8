#!/usr/bin/env python3
"""Reads the traces bench/liggghts_contact/run.sh wrote and prints the comparison table (Markdown).

Per case and code: the coefficient of restitution e = (rebound normal velocity) / (impact normal velocity)
and the contact duration t_c. The normal velocity is the relative velocity of the two contact partners
(a wall is at rest; a free partner sphere of the same mass has v_partner = v0 - v by momentum, which is
how the dosator trace, holding the moving sphere only, gives it). Both traces are reduced the same way:
contact = overlap > 0 at a row; its start and end are placed between rows by the normal velocity of the
first and last row in contact (exact to O(dt^2)), and e uses the velocity of the last row, which after
separation is constant (no gravity). A case whose spheres are still touching at the end is 'in contact' (with the overlap at the end).
It also prints the largest |relative difference| of e and t_c over the cases where LIGGGHTS does not
clamp the normal force (Hertz by default; Luding with kc > 0 or f0 < 0, or limitForce off).
"""
import argparse
import csv
import pathlib


def read_dosator(path, wall, v0z):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            v = float(r["v_z"])
            rows.append((float(r["t"]), float(r["delta_n"]), v if wall else 2.0 * v - v0z))
    return rows


def read_liggghts(path, wall, radius, dt):
    rows = []
    with open(path) as f:
        next(f)  # title line
        for line in f:
            step, z1, v1, z2, v2 = (float(x) for x in line.split())
            overlap = radius - z1 if wall else 2.0 * radius - (z1 - z2)
            rows.append((step * dt, max(overlap, 0.0), v1 - v2))
    return rows


def measure(rows, speed):
    """(e, t_c, delta_max, separated, final overlap) of one trace of rows (t, overlap, normal velocity)."""
    touching = [i for i, r in enumerate(rows) if r[1] > 0.0]
    if not touching:
        raise SystemExit("liggghts_contact: a trace without contact")
    first, last = touching[0], touching[-1]
    t0, d0, v0 = rows[first]
    t1, d1, v1 = rows[last]
    start = t0 - d0 / abs(v0)
    separated = last < len(rows) - 1
    end = t1 + d1 / v1 if separated and v1 > 0.0 else float("nan")
    e = rows[-1][2] / speed if separated else float("nan")
    return e, end - start, max(r[1] for r in rows), separated, rows[-1][1]


def rel(a, b):
    return (a - b) / b


def fmt_rel(x):
    return "n/a" if x != x else f"{100.0 * x:+.3f} %"


def cells(x, ref):
    """e, t_c [us] of trace result x and their relative differences to ref (both separated).
    A pair still in contact at the end: its overlap then, and the relative difference of that overlap."""
    if not x[3]:
        return [f"in contact, {1e9 * x[4]:.1f} nm", "n/a" if ref[3] else fmt_rel(rel(x[4], ref[4])), "-", "n/a"]
    both = ref[3]
    return [f"{x[0]:.4f}", fmt_rel(rel(x[0], ref[0])) if both else "n/a",
            f"{1e6 * x[1]:.3f}", fmt_rel(rel(x[1], ref[1])) if both else "n/a"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("--radius", type=float, required=True)
    ap.add_argument("--k1", type=float, required=True)
    ap.add_argument("--k2max", type=float, required=True)
    ap.add_argument("--phi-f", type=float, required=True)
    ap.add_argument("--dts", nargs=2, required=True, help="dt and dt/2 as run.sh named them")
    a = ap.parse_args()
    work = pathlib.Path(a.work)
    dt, dt2 = a.dts
    rows = []
    for line in (work / "cases.txt").read_text().split("\n"):
        if not line.strip():
            continue
        name, model, partner, e_set, kc, f0, speed = line.split()
        speed, wall = float(speed), partner == "wall"
        case = work / name

        def dos(t):
            return measure(read_dosator(case / f"dosator-{t}.csv", wall, -speed), speed)

        def lig(t, tag=""):
            return measure(read_liggghts(case / f"liggghts{tag}-{t}.txt", wall, a.radius, float(t)), speed)

        d, d2, lg, lg2, alt = dos(dt), dos(dt2), lig(dt), lig(dt2), lig(dt, "-alt")
        chi = "-"
        if model == "luding":
            r_eff = a.radius if wall else a.radius / 2.0
            chi = f"{d[2] / (a.k2max / (a.k2max - a.k1) * a.phi_f * 2.0 * r_eff):.2f}"
        conv = float("nan")
        if all(x[3] for x in (d, d2, lg, lg2)):
            conv = max(abs(rel(x[i], y[i])) for x, y in ((d, d2), (lg, lg2)) for i in (0, 1))
        rows.append((name, model, e_set, kc, f0, speed, chi, d, lg, alt, conv))

    print(f"Table 1: dosator against LIGGGHTS with its defaults (dt = {dt} s; last column: the largest relative "
          f"change of e or t_c in either code at dt = {dt2} s).\n")
    print("| case | kc [N/m] | f0 [N] | e set | v0 [m/s] | chi | e dosator | e LIGGGHTS | e diff | t_c dosator [us] "
          "| t_c LIGGGHTS [us] | t_c diff | dt/2 change |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, model, e_set, kc, f0, speed, chi, d, lg, alt, conv in rows:
        cd, cl = cells(d, lg), cells(lg, d)
        print(f"| {name} | {kc} | {f0} | {e_set} | {speed:g} | {chi} | {cd[0]} | {cl[0]} | {cd[1]} | {cd[2]} | {cl[2]} "
              f"| {cd[3]} | {'n/a' if conv != conv else f'{100.0 * conv:.3f} %'} |")
    agree = [r for r in rows if r[1] == "hertz" or float(r[3]) > 0 or float(r[4]) < 0]
    print("\n" + summary("Table 1, the cases LIGGGHTS does not clamp", [(r[7], r[8]) for r in agree]))
    print(f"\nTable 2: LIGGGHTS with the other limitForce setting (Hertz: limitForce on, Luding: limitForce off; "
          f"dt = {dt} s) against dosator.\n")
    print("| case | limitForce | e LIGGGHTS | e diff (dosator - LIGGGHTS) | t_c LIGGGHTS [us] | t_c diff |")
    print("|---|---|---|---|---|---|")
    for name, model, e_set, kc, f0, speed, chi, d, lg, alt, conv in rows:
        ca, cd = cells(alt, d), cells(d, alt)
        print(f"| {name} | {'on' if model == 'hertz' else 'off'} | {ca[0]} | {cd[1]} | {ca[2]} | {cd[3]} |")
    luding = [(r[7], r[9]) for r in rows if r[1] == "luding"]
    print("\n" + summary("Table 2, all Luding cases (limitForce off)", luding))


def summary(title, pairs):
    both = [(x, y) for x, y in pairs if x[3] and y[3]]
    if not both:
        return f"{title}: no case where both codes separate."
    de = max(abs(rel(x[0], y[0])) for x, y in both)
    dt = max(abs(rel(x[1], y[1])) for x, y in both)
    stuck = sum(1 for x, y in pairs if not x[3] and not y[3])
    return (f"{title}: largest |relative difference| e {de:.1e}, t_c {dt:.1e} over {len(both)} cases; "
            f"{stuck} case(s) in contact at the end in both codes.")


if __name__ == "__main__":
    main()
