#!/usr/bin/python3
"""The numbers of validation/sensitivity/tall_bed.py against values known without it: traces written here
with a chamber mass linear in time and a tube that turns at a known step, so that every column of the table
follows from arithmetic (run by ctest, label scripts; needs python3-numpy and python3-h5py).

Usage: test_tall_bed.py SCRATCH_DIR
"""
import math
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "sensitivity"))
import tall_bed  # noqa: E402

SCRATCH = sys.argv[1]
del sys.argv[1:]


def write_trace(name, box=6.5e-3, until_ms=100.0, bed_config="", partial=False, steps=1000):
    """A trace sampled every 0.5 ms to until_ms: mass 0.1 mg per ms (kg in the file), the tube at
    |t - 70 ms| (lowest at 70 ms), d = 1.9 mm and walls 0.3 mm thick (outer diameter 2.5 mm)."""
    os.makedirs(SCRATCH, exist_ok=True)
    path = os.path.join(SCRATCH, name)
    t = np.arange(0.0, until_ms + 1e-9, 0.5) * 1e-3
    with h5py.File(path, "w") as f:
        f["trace/t"] = t
        f["trace/mass"] = 0.1e-6 * (t * 1e3)
        f["trace/z"] = np.abs(t - 70e-3)
        f.attrs["box_x"] = box
        f.attrs["inner_diameter"] = 1.9e-3
        f.attrs["wall_thickness"] = 0.3e-3
        f.attrs["particles"] = 12345
        f.attrs["steps"] = steps
        f.attrs["bed_config"] = bed_config
        if partial:
            f.attrs["partial"] = 1
    return path


class Row(unittest.TestCase):
    def test_geometry_columns(self):
        r = tall_bed.row(write_trace("box.h5"))
        # margin = (box - outer) / 2 = (6.5 - 2.5) / 2 mm; area = pi 2.5^2 / 4 / 6.5^2.
        self.assertAlmostEqual(r["box_mm"], 6.5, delta=1e-12)
        self.assertAlmostEqual(r["margin_mm"], 2.0, delta=1e-12)
        self.assertAlmostEqual(r["area"], math.pi * 2.5**2 / 4 / 6.5**2, delta=1e-12)
        self.assertEqual(r["particles"], 12345)

    def test_masses_of_a_whole_trace(self):
        r = tall_bed.row(write_trace("whole.h5"))
        # Linear in time, so the interpolation is exact: 0.1 mg per ms.
        for ms in (20.0, 40.0, 60.0):
            self.assertAlmostEqual(r[ms], 0.1 * ms, delta=1e-9)
        self.assertAlmostEqual(r["bottom"], 7.0, delta=1e-9)  # the sample where the tube is lowest
        self.assertAlmostEqual(r["final"], 10.0, delta=1e-9)
        self.assertAlmostEqual(r["t_end"], 100.0, delta=1e-9)

    def test_a_partial_trace_stops_where_it_stops(self):
        # Computed to 50 ms: no 60 ms column, the tube has not turned (its lowest sample is the last), and
        # a partial trace has no final mass.
        r = tall_bed.row(write_trace("partial.h5", until_ms=50.0, partial=True))
        self.assertAlmostEqual(r[40.0], 4.0, delta=1e-9)
        self.assertIsNone(r[60.0])
        self.assertIsNone(r["bottom"])
        self.assertIsNone(r["final"])
        # Past the bottom but still partial: the bottom is known, the final mass is not.
        r = tall_bed.row(write_trace("partial_past.h5", until_ms=80.0, partial=True))
        self.assertAlmostEqual(r["bottom"], 7.0, delta=1e-9)
        self.assertIsNone(r["final"])


class Made(unittest.TestCase):
    def test_how_the_bed_was_made(self):
        self.assertEqual(tall_bed.made("[box]\nsize_x = 8e-3\ntiles_x = 2\ntiles_y = 2  # cells\n"),
                         "cell tiled 2 x 2")
        self.assertEqual(tall_bed.made("# tiled 3 x 3 copies by dosator tile-bed\n[box]\n"), "tile-bed 3 x 3")
        self.assertEqual(tall_bed.made("[box]\nsize_x = 8e-3\n"), "settled whole")


if __name__ == "__main__":
    unittest.main(verbosity=2)
