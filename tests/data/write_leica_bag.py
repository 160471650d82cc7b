#!/usr/bin/python3
"""Writes a ROS1 bag shaped as EuRoC's Machine Hall bags hold their ground
truth, for eva's tests: /leica/position, geometry_msgs/PointStamped (the
Leica MS50 laser tracker's position, no attitude), from the first rows of a
EuRoC ground-truth CSV, stamped (header and bag time) with its nanosecond
stamps, with Debian's python3 rosbag module.

usage: write_leica_bag.py EUROC.csv OUT.bag [ROWS]
"""
import sys

import genpy
import rosbag
from geometry_msgs.msg import PointStamped

src, dst = sys.argv[1:3]
rows = int(sys.argv[3]) if len(sys.argv) > 3 else 500
with rosbag.Bag(dst, "w") as bag:
    lines = [l for l in open(src) if l.strip() and not l.startswith("#")][:rows]
    for seq, line in enumerate(lines):
        f = line.split(",")
        m = PointStamped()
        m.header.seq = seq
        m.header.stamp = genpy.Time(nsecs=int(f[0]))
        m.header.frame_id = "leica"
        m.point.x, m.point.y, m.point.z = (float(v) for v in f[1:4])
        bag.write("/leica/position", m, m.header.stamp)
