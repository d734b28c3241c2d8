#!/usr/bin/python3
"""Generate the validation run configurations of the thesis' Table 4 (validation/README.md).

Usage: validation/generate_runs.py [--check]

Writes, from validation/table4-validation.csv and the constants below (stdlib only):
  runs/full/      24 dosing runs (12 Luding + 12 Hertz) at thesis scale, 14 beds (model x h x box), suite.toml
  runs/ci/        the ci variant of the 12 Luding runs, 3 beds (one per h), suite.toml  (ctest label validation)
  runs/ci-hertz/  the ci variant of the 12 Hertz runs, 3 beds, suite.toml                 (on demand)
The generated TOML is committed; rerun this script after changing it and commit the result.
--check: exit 1 (listing the files) if any generated file differs from what is on disk (no writes).
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# Thesis Table 3 (Luding) and Table 2 (Hertz), with the settling velocities of the calibration (3.2.3).
# Hertz bond_number: Table 2's 400 gives this engine a 900 kg/m^3 bed against the thesis' 807.6; 6656.49 is
# this project's calibration on the bulk density at the thesis' v_set = 0.6 m/s (803.5 kg/m^3, -0.5 %;
# validation/calibration/README.md, "This project's Table 2"; issue 16): kept after the dosed masses
# of run 8 with four variants of the Hertz cohesion came out alike ("The decision on the Hertz set" there).
HERTZ_BOND_NUMBER = 6656.49
LUDING = [("k1", 100.0), ("k2max", 800.0), ("kc", 33.0), ("phi_f", 0.05), ("f0", -1e-5),
          ("restitution", 0.8), ("mu_s", 0.8), ("mu_d", 0.3), ("f_k", 0.8), ("f_gamma", 0.2)]
HERTZ = [("youngs_modulus", 25e6), ("poisson_ratio", 0.3), ("restitution", 0.45), ("friction", 0.5),
         ("bond_number", HERTZ_BOND_NUMBER)]
MODELS = {
    "luding": {"table": LUDING, "v_set": 0.8, "thesis_bulk_density": 819.1, "title": "Luding model (Table 3)"},
    "hertz": {"table": HERTZ, "v_set": 0.6, "thesis_bulk_density": 807.6, "title": "Hertz model (Table 2)"},
}
PSD_DIAMETERS_UM = [100, 130, 160, 190, 220]      # thesis Fig. 11, 5 classes, mean 160 um
PSD_FRACTIONS = [0.1, 0.2, 0.4, 0.2, 0.1]         # our reading of Fig. 11 (NOTES item 6)
DENSITY = 1539.0                                  # kg/m^3, Lactohale 100
GAP = 0.6e-3                                     # z_e (NOTES item 6: Section 4 reference value)
WALL = 0.3e-3                                     # tube wall thickness (docs/bed-and-dose.md)
SEED = 8
PARTICLES_PER_MM3 = 230.0                         # thesis PSD at solid fraction ~0.55 (NOTES)

# The measured bed-to-bed scatter of the final mass (the report reads every deviation against it; issue 17):
# the same run on beds that differ only in the seed. Each entry is measured on one run and applied to the
# runs of its class (stated in `what`); the masses are the traces' final masses [mg]. Keyed by suite name.
SCATTER = {
    "full": [
        {"model": "luding", "runs": [1, 8],
         "finals_mg": [5.697, 5.585, 5.723, 5.590],
         "what": "run 1 on four 4.5 mm beds (seeds 8-11, dt 2e-7 s; validation/sensitivity/README.md, "
                 "'Scatter'), applied to the h = 5 mm runs at 2500 cph"},
        {"model": "luding", "runs": [3, 4, 5, 6, 9, 10, 11, 12],
         "finals_mg": [10.156, 9.978],
         "what": "run 4 on two 8 mm beds (seed 8, one settled whole, one tiled 2 x 2 from a 4 mm cell; "
                 "validation/sensitivity/README.md, 'Tiled beds'), applied to the tall-bed runs (h = 10, 12.5 mm)"},
        {"model": "luding", "runs": [2, 7],
         "finals_mg": [5.6530, 5.6804, 5.8096],
         "what": "run 2 on three 4.5 mm beds (seeds 8-10, dt 2e-7 s; validation/report/NOTES.md, "
                 "run 2), applied to the h = 5 mm runs at 500 cph"},
    ],
}

# Scales. length_scale multiplies the bed height h and the chamber length cl (d, z_e, n unchanged);
# psd_scale multiplies every particle diameter. See validation/README.md for the reasoning.
# box_margin_mm: the periodic box of a run is its outer tube diameter + 2 x margin, rounded up to 0.5 mm
# (None: the fixed box_mm for every run); a dict maps the bed height h [mm] to its margin. bed_dt: the time step of bed creation, dt that of the dosing runs.
SCALES = {
    "full": {
        "psd_scale": 1,
        # The margin from the evidence of validation/sensitivity/README.md ("Box"): at h = 5 mm runs 1 and 8
        # give the same dosed mass (within the bed-to-bed scatter) at 1.0 mm as at 2.75 mm, and 0.5 mm is
        # biased (+5 % final, +10 % bottom); so 1.0 mm there (boxes 4.5 and 6 mm, a third of the particles).
        # The tall beds (h = 10, 12.5 mm) keep 2.75 mm: run 4 (h = 10 mm) in the 4.5 and 8 mm boxes differs by
        # 14 % (sensitivity/README.md, "A tall bed"; issue 17 item 2): more powder is displaced there and the
        # small periodic box pushes it into the chamber. Whether 2.75 mm is enough: a 13.5 mm box (tiled).
        "box_margin_mm": {5.0: 1.0, 10.0: 2.75, 12.5: 2.75}, "length_scale": 1.0, "bed_dt": 1e-7, "dt": 2e-7,
        # Tall beds are settled in a quarter of their box and tiled 2 x 2 (box.tiles_x, tiles_y;
        # docs/bed-and-dose.md, "Tiles"): a quarter of the settling's cost, and a tiled bed doses as a
        # settled one (validation/sensitivity/README.md, "Tiled beds": run 1 on a 2 x 2 tiling +1.3 %, inside
        # the bed-to-bed scatter; run 4 on its tiled 8 mm bed against the settled one). The h = 5 mm beds are
        # cheap and stay settled whole.
        "bed_tiles": {5.0: 1, 10.0: 2, 12.5: 2},
        "output_every": 500, "checkpoint_minutes": 10, "reuse": True,
        "why": "thesis scale: thesis PSD; periodic box per tube and bed height: outer diameter + 2 x 1.0 mm at h = "
               "5 mm (4.5, 6 mm for d = 1.9, 3.4 mm), + 2 x 2.75 mm at h = 10, 12.5 mm (8, 9, 9.5 mm for d = 1.9, "
               "2.8, 3.4 mm: at h = 10 mm the 1.0 mm margin gives run 4 +14 %; box-size runs in validation/sensitivity/); dt = 2e-7 s for dosing "
               "(dt run: 1e-7 s within the bed-to-bed scatter), 1e-7 s for bed creation",
    },
    "ci": {
        "psd_scale": 3, "box_mm": 5, "box_margin_mm": None, "length_scale": 0.5, "bed_dt": 1e-6, "dt": 1e-6,
        "bed_tiles": {5.0: 1, 10.0: 1, 12.5: 1},
        "output_every": 250, "checkpoint_minutes": 60, "reuse": False,
        "why": "regression scale: PSD x 3 (300-660 um), 5 x 5 mm box (outer tube 4.0 mm fits), h and cl halved "
               "(d, z_e, machine speed unchanged), dt = 1e-6 s (Luding collision time on k2max / 11)",
    },
}
HEIGHTS_MM = [5.0, 10.0, 12.5]


def fmt(v):
    """A float as TOML, short and exact (repr round-trips)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        r = repr(float(v))
        return r
    return '"%s"' % v


def dec(x, exp):
    """x * 10^exp written as the decimal literal "<x>e<exp>" (TOML parses it to the nearest double, which
    x * 1e-3 computed in binary is not always: 100 * 1e-6 != 100e-6)."""
    return "%se%d" % (repr(float(x)).rstrip("0").rstrip(".") if x != int(x) else "%d" % x, exp)


def box_mm(scale, d_mm, h_mm):
    """Side of the periodic box [mm] for a tube of inner diameter d_mm in a bed of height h_mm at this scale."""
    s = SCALES[scale]
    if s["box_margin_mm"] is None:
        return s["box_mm"]
    margin = s["box_margin_mm"][h_mm]
    return math.ceil((d_mm + 2 * WALL * 1e3 + 2 * margin) * 2 - 1e-9) / 2


def bed_name(scale, model, h_mm, box):
    """Beds are shared by the runs of one model, h and box; the ci names carry no box (one box there)."""
    base = "bed_%s_h%s" % (model, hname(h_mm))
    return base if SCALES[scale]["box_margin_mm"] is None else base + "_box" + hname(box)


def hname(h_mm):
    return ("%g" % h_mm).replace(".", "p")


def duration(n_cph, h, z_e=GAP):
    """Dip-and-withdraw duration [s] of Eq. 26-30 with z0 = h + 1 mm (engine/include/dosator/process/motion.hpp)."""
    v_hat = 1.43e-4 * n_cph * math.pi / 2
    omega = 4 * math.pi * n_cph / 3600
    ratio = (h + 1e-3 - z_e) * omega / v_hat
    theta = math.acos(ratio - 1) + math.pi
    return 2 * (2 * math.pi - theta) / omega


def read_table4():
    rows = []
    with open(os.path.join(HERE, "table4-validation.csv"), newline="") as f:
        for rec in csv.DictReader(line for line in f if not line.startswith("#")):
            rows.append({k: (int(v) if k == "run" else float(v)) for k, v in rec.items()})
    return rows


def material_block(model, scale):
    """The model's table. At a coarser PSD the Luding pull-off force f0 (an absolute force, Table 3) is
    multiplied by psd_scale^3 like the particle weight, so that |f0| / (m g) stays the thesis' (~300 for the
    mean particle): with -1e-5 N at PSD x 3 the plug barely holds, and a last-bit change of the input moves the
    ci dosed mass by 5-10 %; with the scaled f0 by 0.1 % (validation/README.md). Hertz cohesion is the Bond
    number (relative to the weight already), so nothing changes there."""
    k = SCALES[scale]["psd_scale"] ** 3
    lines = ["[%s]" % model]
    for key, v in MODELS[model]["table"]:
        if model == "luding" and key == "f0" and k != 1:
            lines.append("f0 = %s   # N: Table 3's -1e-5 N x %d (psd_scale^3: same pull-off / weight)" % (fmt(v * k), k))
        elif model == "hertz" and key == "bond_number":
            lines.append("bond_number = %s   # Table 2: 400; calibrated on the bulk density (validation/calibration/README.md)" % fmt(v))
        else:
            lines.append("%s = %s" % (key, fmt(v)))
    return "\n".join(lines) + "\n"


def bed_tiles(scale, h_mm):
    """Copies of the settling cell in x and in y (1: the bed is settled whole)."""
    return SCALES[scale]["bed_tiles"][h_mm]


def tiles_block(scale, h_mm, box):
    n = bed_tiles(scale, h_mm)
    if n == 1:
        return ""
    return ("# settled in one %g x %g mm cell and tiled %d x %d (docs/bed-and-dose.md, \"Tiles\")\n"
            "tiles_x = %d\ntiles_y = %d\n" % (box / n, box / n, n, n, n, n))


def bed_file(scale, model, h_mm, box):
    s = SCALES[scale]
    m = MODELS[model]
    h = dec(h_mm * s["length_scale"], -3)
    diam = [dec(d * s["psd_scale"], -6) for d in PSD_DIAMETERS_UM]
    return (
        "# GENERATED by validation/generate_runs.py: edit the script, not this file.\n"
        "# %s bed, scale %s: %s.\n"
        "# Table 4 bed height %g mm%s, box %g x %g mm; v_set = %g m/s (thesis 3.2.3: %.1f kg/m^3 bulk density).\n"
        'model = "%s"\nseed = %d\ndt = %s\n\n'
        "[box]\nsize_x = %s\nsize_y = %s\n%s\n"
        "[particles]\ndensity = %s\ndiameters = [%s]\nnumber_fractions = [%s]\n\n"
        "[bed]\nheight = %s\nsettling_velocity = %s\ninsertion_solid_fraction = 0.33\n\n%s"
        % (m["title"], scale, s["why"], h_mm,
           "" if s["length_scale"] == 1 else " (x %g here)" % s["length_scale"], box, box,
           m["v_set"], m["thesis_bulk_density"], model, SEED, fmt(s["bed_dt"]), dec(box, -3), dec(box, -3), tiles_block(scale, h_mm, box),
           fmt(DENSITY), ", ".join(diam), ", ".join(fmt(x) for x in PSD_FRACTIONS),
           h, fmt(m["v_set"]), material_block(model, scale)))


def run_file(scale, model, row):
    s = SCALES[scale]
    cl = dec(row["cl_mm"] * s["length_scale"], -3)
    return (
        "# GENERATED by validation/generate_runs.py: edit the script, not this file.\n"
        "# Table 4 run %d, %s, scale %s: n = %g cph, d = %g mm, cl = %g mm, h = %g mm, z_e = 0.6 mm%s.\n"
        "# Experiment %.1f mg; thesis Hertz %.1f mg, Luding %.1f mg.\n"
        'model = "%s"\ndt = %s\n\n'
        "[process]\nmachine_speed = %s\ngap = %s\n\n"
        "[tube]\ninner_diameter = %s\nchamber_length = %s\nwall_thickness = %s\n\n"
        "[output]\nevery = %d\ncheckpoint_minutes = %s\n\n%s"
        % (row["run"], MODELS[model]["title"], scale, row["n_cph"], row["d_mm"], row["cl_mm"], row["h_mm"],
           "" if s["length_scale"] == 1 else " (cl and h x %g here)" % s["length_scale"],
           row["experiment_mg"], row["hertz_mg"], row["luding_mg"], model, fmt(s["dt"]), fmt(row["n_cph"]),
           dec(GAP * 1e3, -3), dec(row["d_mm"], -3), cl, dec(WALL * 1e3, -3), s["output_every"], fmt(s["checkpoint_minutes"]),
           material_block(model, scale)))


def estimate(scale, row):
    """(particles, steps) of one run: box area x h x particle density, duration / dt."""
    s = SCALES[scale]
    h = row["h_mm"] * 1e-3 * s["length_scale"]
    particles = box_mm(scale, row["d_mm"], row["h_mm"]) ** 2 * (h * 1e3) * PARTICLES_PER_MM3 / s["psd_scale"] ** 3
    steps = duration(row["n_cph"], h) / s["dt"]
    return particles, steps


def bed_estimate(scale, model, h_mm, box):
    """(particles inserted, steps) of creating one bed (of its settling cell, when tiled). Inserted: bed.fill_factor (1.2) x the bed at solid
    fraction 0.55 (docs/bed-and-dose.md, bed.count; measured 87,414 for the 74,948 kept of bed_luding_h5_box8).
    Simulated time: the inserted column (fill 1.2 x 0.55 / insertion solid fraction 0.33 = 2 h tall) falls at
    v_set, then ~2 ms of relaxation; measured: Luding h = 5 mm, v_set 0.8 m/s settled after 14.0-14.6 ms
    (predicted 14.5, validation/report/NOTES.md), Hertz h = 5 mm, v_set 0.6 m/s, 19.6 ms (predicted 18.7,
    validation/calibration/README.md)."""
    s = SCALES[scale]
    h = h_mm * 1e-3 * s["length_scale"]
    cell = box / bed_tiles(scale, h_mm)  # a tiled bed settles one cell
    particles = 1.2 * cell ** 2 * (h * 1e3) * PARTICLES_PER_MM3 / s["psd_scale"] ** 3
    seconds = 1.2 * 0.55 / 0.33 * h / MODELS[model]["v_set"] + 2e-3
    return particles, seconds / s["bed_dt"]


def suite(name, scale, models, rows):
    s = SCALES[scale]
    out = {}
    lines = ["# GENERATED by validation/generate_runs.py: edit the script, not this file.",
             "# Manifest of the %s suite (read by `dosator validate --suite %s`, validation/README.md)." % (name, name),
             'suite = "%s"' % name,
             'description = "%s"' % s["why"],
             'table4 = "../../table4-validation.csv"',
             ('reference = "../../reference/%s"' % name) if scale != "full" else
             "# no reference: the full suite writes the Table 4 report (validation/report/README.md)",
             "reuse = %s   # reuse finished beds and traces in the work folder (--fresh overrides)" % fmt(s["reuse"]),
             ] + ([] if scale != "full" else [
             "# finished traces are kept here (committed, 0.1-0.3 MB each), so the report fills up across",
             "# machines and sessions; beds are not (20-60 MB): validation/README.md, 'The trace store'",
             'store = "../../report/traces"',
             ]) + [
             "",
             "# Comparison with the reference: a sample passes if |new - ref| <= abs + rel * max(|new|, |ref|).",
             "# 0 / 0 = bitwise: the engine is deterministic for any thread count (README.md), and DEM is chaotic,",
             "# so a last-bit difference anywhere grows to a different packing; no tolerance separates that",
             "# from a real change (validation/README.md, 'Tolerances').",
             "[tolerance]", "rel = 0.0", "abs = 0.0", ""]
    beds_needed = []
    for model in models:
        for row in rows:
            key = (model, row["h_mm"], box_mm(scale, row["d_mm"], row["h_mm"]))
            if key not in beds_needed:
                beds_needed.append(key)
    total = 0.0
    for model, h, box in beds_needed:
        bname = bed_name(scale, model, h, box)
        out[bname + ".toml"] = bed_file(scale, model, h, box)
        particles, steps = bed_estimate(scale, model, h, box)
        total += particles * steps
        lines += ["[[bed]]", 'name = "%s"' % bname, 'config = "%s.toml"' % bname,
                  "estimated_particles = %d" % round(particles), "estimated_steps = %d" % round(steps), ""]
    for model in models:
        for row in rows:
            rname = "run%02d_%s" % (row["run"], model)
            out[rname + ".toml"] = run_file(scale, model, row)
            particles, steps = estimate(scale, row)
            total += particles * steps
            lines += ["[[run]]", 'name = "%s"' % rname, "table4_run = %d" % row["run"], 'model = "%s"' % model,
                      'bed = "%s"' % bed_name(scale, model, row["h_mm"], box_mm(scale, row["d_mm"], row["h_mm"])),
                      'config = "%s.toml"' % rname,
                      "estimated_particles = %d" % round(particles), "estimated_steps = %d" % round(steps), ""]
    for e in SCATTER.get(name, []):
        lines += ["[[scatter]]", 'model = "%s"' % e["model"], "runs = [%s]" % ", ".join(str(r) for r in e["runs"]),
                  "finals_mg = [%s]" % ", ".join(fmt(m) for m in e["finals_mg"]), 'what = "%s"' % e["what"], ""]
    lines.insert(7, "# estimated cost: %.3g particle-steps in all" % total)
    out["suite.toml"] = "\n".join(lines)
    return out


def main():
    check = "--check" in sys.argv[1:]
    rows = read_table4()
    suites = {"full": suite("full", "full", ["luding", "hertz"], rows),
              "ci": suite("ci", "ci", ["luding"], rows),
              "ci-hertz": suite("ci-hertz", "ci", ["hertz"], rows)}
    stale = []
    for name, files in suites.items():
        d = os.path.join(HERE, "runs", name)
        os.makedirs(d, exist_ok=True)
        for fname, text in sorted(files.items()):
            path = os.path.join(d, fname)
            old = open(path).read() if os.path.exists(path) else None
            if old == text:
                continue
            stale.append(os.path.relpath(path, HERE))
            if not check:
                with open(path + ".tmp", "w") as f:
                    f.write(text)
                os.replace(path + ".tmp", path)
        # Generated files this script no longer writes (e.g. beds of a former box) go.
        for fname in sorted(os.listdir(d)):
            path = os.path.join(d, fname)
            if fname in files or not fname.endswith(".toml"):
                continue
            with open(path) as f:
                if not f.readline().startswith("# GENERATED by validation/generate_runs.py"):
                    continue
            stale.append(os.path.relpath(path, HERE) + " (removed)")
            if not check:
                os.remove(path)
    if check:
        if stale:
            print("generate_runs.py --check: out of date: " + ", ".join(stale))
            return 1
        print("generate_runs.py --check: all generated files are up to date")
        return 0
    print("generate_runs.py: %d file(s) written%s" % (len(stale), (": " + ", ".join(stale)) if stale else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
