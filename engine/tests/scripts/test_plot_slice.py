#!/usr/bin/python3
"""The numbers of engine/scripts/plot_slice.py against values known without it.

Usage: test_plot_slice.py TUBE_VTU D CL GAP CPH DT  (the tube mesh of a dose's snapshot at the end of dipping
and that run's inner diameter, chamber length, gap [m], machine speed [capsules/h] and time step [s])
"""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import plot_slice  # noqa: E402

TUBE, D, CL, GAP, CPH, DT = sys.argv[1], *map(float, sys.argv[2:7])
del sys.argv[1:]


class TubeFromMesh(unittest.TestCase):
    def test_geometry_at_the_end_of_dipping(self):
        g = plot_slice.tube_geometry(plot_slice.arrays(TUBE))
        # The mesh's vertices are written at %.9g: radii and lengths come back within ~1e-9 relative.
        self.assertAlmostEqual(g["r_inner"], D / 2, delta=1e-8 * D)
        self.assertAlmostEqual(g["z_piston"] - g["z_edge"], CL, delta=1e-8 * CL)
        self.assertGreater(g["r_outer"], g["r_inner"])
        # The snapshot is the first step at or after the turning point of Eq. 27, where the speed is zero:
        # z - z_e = v_hat/omega (1 - cos(omega (t - t_b))) <= v_hat omega dt^2 / 2 for 0 <= t - t_b < dt, with
        # v_hat = 1.43e-4 n pi/2 (Eq. 28) and omega = 4 pi n/3600 (Eq. 29); plus the %.9g rounding.
        v_hat = 1.43e-4 * CPH * math.pi / 2
        omega = 4 * math.pi * CPH / 3600
        self.assertGreaterEqual(g["z_edge"], GAP * (1 - 1e-8))
        self.assertLessEqual(g["z_edge"] - GAP, 0.5 * v_hat * omega * DT**2 + 1e-8 * GAP)


def chamber(r_inner=1e-3, cl=2e-3):
    return dict(axis_x=0.0, axis_y=0.0, r_inner=r_inner, r_outer=1.3 * r_inner, z_edge=0.0, z_piston=cl)


class Section(unittest.TestCase):
    def test_cut_radius(self):
        # A sphere of radius R at distance dy from the plane is cut in a circle of radius sqrt(R^2 - dy^2):
        # dy = 0.6 R gives 0.8 R; |dy| >= R is not cut.
        R = 1e-4
        particles = {"Points": np.array([[0, 0.6 * R, 1e-3], [0, -0.6 * R, 1e-3], [0, R, 1e-3], [0, 2 * R, 0]]),
                     "radius": np.full(4, R)}
        x, z, rc = plot_slice.section(particles, chamber())
        np.testing.assert_allclose(rc, [0.8 * R, 0.8 * R], rtol=1e-12)

    def test_area_fraction_of_known_circles(self):
        # 24 discs of radius R on a grid, none touching, all inside a 2 x 2 mm section: n pi R^2 / (2 r_i cl).
        # Centre sampling at a pixel of R/50 counts the lattice points in each disc, which differ from
        # pi (50)^2 by O(50^(2/3)) (the Gauss circle problem): well below 1 %.
        R, g = 1e-4, chamber()
        xs, zs = np.meshgrid(np.linspace(-0.75e-3, 0.75e-3, 4), np.linspace(0.2e-3, 1.8e-3, 6))
        x, z = xs.ravel(), zs.ravel()
        _, covered, overall = plot_slice.area_fraction(x, z, np.full(x.size, R), g, R / 50)
        expected = x.size * math.pi * R**2 / (2 * g["r_inner"] * (g["z_piston"] - g["z_edge"]))
        self.assertAlmostEqual(overall, expected, delta=0.01 * expected)
        # Overlapping discs count once (the union): two coincident discs cover what one does.
        _, _, twice = plot_slice.area_fraction(np.r_[x, x], np.r_[z, z], np.full(2 * x.size, R), g, R / 50)
        self.assertEqual(twice, overall)

    def test_a_disc_outside_the_chamber_counts_nothing(self):
        R, g = 1e-4, chamber()
        _, _, overall = plot_slice.area_fraction(np.array([1.2e-3, 0.0]), np.array([1e-3, 2.2e-3]),
                                                 np.full(2, R), g, R / 20)
        self.assertEqual(overall, 0.0)

    def test_bins_average_whole_rows(self):
        rows = np.arange(10) * 1.0 + 0.5
        covered = np.zeros((10, 4), dtype=bool)
        covered[:5, :] = True
        z, f = plot_slice.binned(rows, covered, 5.0)
        np.testing.assert_allclose(f, [1.0, 0.0])
        np.testing.assert_allclose(z, [2.5, 7.5])


if __name__ == "__main__":
    unittest.main(verbosity=2)
