#!/usr/bin/python3
"""The plane of the plots' top views (scripts/eva_plot_common.py): the two
axes of largest extent, or the one --plot-mode names."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from eva_plot_common import np, plane_axes  # noqa: E402


class PlaneAxesTest(unittest.TestCase):
    def test_a_ground_plane_in_x_z_is_drawn_in_x_z(self):
        # KITTI 00's camera frame: the car drives in x and z, y is height.
        t = np.linspace(0, 10, 200)
        kitti = np.vstack([100 * np.cos(t), 0.5 * np.sin(3 * t), 80 * np.sin(t)]).T
        self.assertEqual(plane_axes("auto", kitti), (0, 2))

    def test_a_flight_in_x_y_is_drawn_in_x_y_and_the_mode_wins(self):
        t = np.linspace(0, 10, 200)
        flight = np.vstack([t, 0.3 * t, 1 + 0.01 * t]).T
        self.assertEqual(plane_axes("auto", flight), (0, 1))
        self.assertEqual(plane_axes("yz", flight), (1, 2))
        self.assertEqual(plane_axes("xz", flight, flight), (0, 2))


if __name__ == "__main__":
    unittest.main()
