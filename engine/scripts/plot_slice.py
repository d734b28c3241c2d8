#!/usr/bin/python3
"""A slice through the plug: the particles cut by the vertical plane through the tube's axis (thesis Fig. 21).

Usage: plot_slice.py --particles particles_N.vtu --tube tube_N.vtu --out slice.png [--csv slice.csv]
                     [--pixel METRES] [--title TEXT]

Reads two ParaView snapshots of `dosator dose` (docs/file-formats.md): the particles (centres, radius) and
the tube's surface mesh. The tube's geometry comes from the mesh alone: the axis is the mean of its vertices
(the rings are symmetric about it), the inner radius the smallest non-zero distance of a vertex from the
axis, the outer radius the largest, the lower edge the lowest vertex and the piston face the highest vertex
on the inner radius. A sphere of radius r whose centre lies at a distance dy from the plane is cut in a
circle of radius sqrt(r^2 - dy^2). The chamber (inner radius, lower edge to piston face) is rasterised at
`--pixel` (default: a tenth of the smallest radius) and the fraction of its pixels inside any circle is
the section's area fraction, overall and in bins of the chamber's height one smallest radius high (the
right-hand panel). By
Delesse's principle (stereology) the area fraction of a random section is the volume fraction in
expectation; a plane through the axis weights the region near the wall less than the volume does (by
radius), so the two are close but not the same for a layered plug.

Writes the PNG (and the CSV: bin centre above the lower edge [m], area fraction; a last row 'all') and prints
one line with the overall fraction. Exit status 1 with a one-line reason for a file it cannot read.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np


def arrays(path):
    """The named DataArrays (and the points) of an ASCII VTU written by dosator."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ValueError(f"not a VTK XML file ({e})")
    piece = root.find("./UnstructuredGrid/Piece")
    if piece is None:
        raise ValueError("no UnstructuredGrid Piece")
    out = {}
    for a in piece.iter("DataArray"):
        name = a.get("Name")
        if a.get("format") != "ascii":
            raise ValueError(f"DataArray {name}: only ascii is read")
        values = np.array((a.text or "").split(), dtype=float)
        comps = int(a.get("NumberOfComponents", "1"))
        out[name] = values.reshape(-1, comps) if comps > 1 else values
    if "Points" not in out:
        raise ValueError("no Points")
    return out


def tube_geometry(mesh):
    v = mesh["Points"]
    if v.ndim != 2 or v.shape[0] < 4:
        raise ValueError("the tube mesh has too few vertices")
    ax, ay = v[:, 0].mean(), v[:, 1].mean()
    r = np.hypot(v[:, 0] - ax, v[:, 1] - ay)
    r_outer = r.max()
    ring = r > 1e-6 * r_outer
    r_inner = r[ring].min()
    z_edge = v[:, 2].min()
    on_inner = ring & (np.abs(r - r_inner) <= 1e-6 * r_outer)
    z_piston = v[on_inner, 2].max()
    if not (r_outer > r_inner > 0 and z_piston > z_edge):
        raise ValueError("the mesh is not a dosator tube (inner/outer radius, lower edge, piston face)")
    return dict(axis_x=ax, axis_y=ay, r_inner=r_inner, r_outer=r_outer, z_edge=z_edge, z_piston=z_piston)


def section(particles, g):
    """Circles (x, z, radius) of the spheres cut by the plane y = axis_y."""
    p = particles["Points"]
    if "radius" not in particles:
        raise ValueError("no point data 'radius'")
    r = particles["radius"]
    if p.shape[0] != r.shape[0]:
        raise ValueError("points and radii differ in number")
    dy = p[:, 1] - g["axis_y"]
    cut = np.abs(dy) < r
    return p[cut, 0], p[cut, 2], np.sqrt(r[cut] ** 2 - dy[cut] ** 2)


def area_fraction(x, z, rc, g, pixel):
    """Covered fraction of the chamber's section, per pixel row and overall (centre sampling)."""
    x0, x1 = g["axis_x"] - g["r_inner"], g["axis_x"] + g["r_inner"]
    z0, z1 = g["z_edge"], g["z_piston"]
    nx, nz = max(1, int(round((x1 - x0) / pixel))), max(1, int(round((z1 - z0) / pixel)))
    px, pz = (x1 - x0) / nx, (z1 - z0) / nz
    covered = np.zeros((nz, nx), dtype=bool)
    cx = x0 + (np.arange(nx) + 0.5) * px
    cz = z0 + (np.arange(nz) + 0.5) * pz
    for xi, zi, ri in zip(x, z, rc):
        i0, i1 = np.searchsorted(cx, xi - ri), np.searchsorted(cx, xi + ri, side="right")
        k0, k1 = np.searchsorted(cz, zi - ri), np.searchsorted(cz, zi + ri, side="right")
        if i0 >= i1 or k0 >= k1:
            continue
        dx = cx[i0:i1][None, :] - xi
        dz = cz[k0:k1][:, None] - zi
        covered[k0:k1, i0:i1] |= dx * dx + dz * dz < ri * ri
    return cz - z0, covered, covered.mean()


def binned(rows, covered, width):
    """Row fractions averaged over bins of `width` (whole pixel rows; the last bin takes the remainder)."""
    pz = rows[1] - rows[0] if rows.size > 1 else width
    per = max(1, int(round(width / pz)))
    edges = list(range(0, rows.size, per))
    z = np.array([rows[k:k + per].mean() for k in edges])
    f = np.array([covered[k:k + per].mean() for k in edges])
    return z, f


def draw(x, z, rc, g, rows, fraction, overall, out, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Rectangle

    mm = 1e3
    margin = max(0.5e-3, 0.4 * g["r_outer"])
    xl, xr = g["axis_x"] - g["r_outer"] - margin, g["axis_x"] + g["r_outer"] + margin
    top = g["z_piston"] + margin
    keep = (x + rc > xl) & (x - rc < xr) & (z - rc < top)
    inside = (np.abs(x - g["axis_x"]) < g["r_inner"]) & (z > g["z_edge"]) & (z < g["z_piston"])
    height = top * mm
    panel = 7.0  # inches of the height; the slice drawn to scale beside a fixed-width profile
    width = max(2.5, panel * (xr - xl) / top)
    fig, (a, b) = plt.subplots(1, 2, sharey=True, figsize=(width + 4.0, panel + 1.0),
                               gridspec_kw={"width_ratios": [width, 2.5]})
    for sel, colour in ((keep & ~inside, "0.65"), (keep & inside, "tab:blue")):
        circles = [Circle((xi * mm, zi * mm), ri * mm) for xi, zi, ri in zip(x[sel], z[sel], rc[sel])]
        a.add_collection(PatchCollection(circles, facecolor=colour, edgecolor="none"))
    wall = g["r_outer"] - g["r_inner"]
    for side in (-1, 1):
        left = g["axis_x"] + (g["r_inner"] if side > 0 else -g["r_outer"])
        a.add_patch(Rectangle((left * mm, g["z_edge"] * mm), wall * mm, (top - g["z_edge"]) * mm,
                              facecolor="0.2", edgecolor="none"))
    a.add_patch(Rectangle(((g["axis_x"] - g["r_inner"]) * mm, g["z_piston"] * mm), 2 * g["r_inner"] * mm,
                          (top - g["z_piston"]) * mm, facecolor="0.45", edgecolor="none"))
    a.axhline(0.0, color="k", lw=1)
    a.set_xlim(xl * mm, xr * mm)
    a.set_ylim(0.0, height)
    a.set_aspect("equal")
    a.set_xlabel("x [mm] (plane y = axis)")
    a.set_ylabel("z [mm] above the floor")
    b.plot(fraction, (g["z_edge"] + rows) * mm, lw=1)
    b.axvline(overall, color="tab:red", lw=1, ls="--", label=f"chamber {overall:.3f}")
    b.set_xlim(0.0, 1.0)
    b.set_xlabel("area fraction of the section [-]")
    b.grid(alpha=0.3)
    b.legend(fontsize=8, loc="lower left")
    fig.suptitle((title or "slice through the tube's axis") + "\nchamber: blue; wall and piston: dark", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(out, dpi=110, format="png")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--particles", required=True)
    p.add_argument("--tube", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--csv")
    p.add_argument("--pixel", type=float, default=0.0)
    p.add_argument("--title", default="")
    a = p.parse_args()
    name = a.particles
    try:
        particles = arrays(a.particles)
        name = a.tube
        g = tube_geometry(arrays(a.tube))
        name = a.particles
        x, z, rc = section(particles, g)
        if rc.size == 0:
            raise ValueError("no particle is cut by the plane through the tube's axis")
        pixel = a.pixel if a.pixel > 0 else 0.1 * float(particles["radius"].min())
        rows, covered, overall = area_fraction(x, z, rc, g, pixel)
        rows, fraction = binned(rows, covered, float(particles["radius"].min()))
        name = a.out
        draw(x, z, rc, g, rows, fraction, overall, a.out, a.title)
        if a.csv:
            name = a.csv
            with open(a.csv, "w") as f:
                f.write("z_above_edge_m,area_fraction\n")
                for zi, fi in zip(rows, fraction):
                    f.write(f"{zi:.9g},{fi:.9g}\n")
                f.write(f"all,{overall:.9g}\n")
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_slice.py: {name}: {e}", file=sys.stderr)
        sys.exit(1)
    print(f"slice: {rc.size} particles cut; area fraction of the chamber's section {overall:.4f} "
          f"(d = {2 * g['r_inner'] * 1e3:.4g} mm, cl = {(g['z_piston'] - g['z_edge']) * 1e3:.4g} mm, "
          f"lower edge at {g['z_edge'] * 1e3:.4g} mm)")


if __name__ == "__main__":
    main()
