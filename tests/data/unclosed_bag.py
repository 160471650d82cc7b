#!/usr/bin/python3
"""ROS1 bags without an index, for eva's tests, with Debian's python3 rosbag.

usage: unclosed_bag.py OUT.bag COMPRESSION
    Records nav_msgs/Odometry on /odom (200 messages at 20 Hz from 10 s,
    p = (0.1 i, 0.02 i^2, 1), chunks of 4 KB, COMPRESSION none, bz2 or lz4)
    and exits without closing the bag, as a recorder killed mid-recording
    leaves it: the whole chunks, no index (index_pos 0).
usage: unclosed_bag.py --reindex IN.bag OUT.bag
    Copies IN to OUT and rebuilds OUT's index with rosbag's own reindex (what
    `rosbag reindex` does): the reference for eva's reading of IN.
"""
import os
import shutil
import sys

import rosbag
import rospy
from nav_msgs.msg import Odometry


def record(path, compression):
    bag = rosbag.Bag(path, "w", compression=compression, chunk_threshold=4096)
    for i in range(200):
        m = Odometry()
        m.header.stamp = rospy.Time.from_sec(10.0 + 0.05 * i)
        m.header.frame_id = "world"
        m.child_frame_id = "base_link"
        m.pose.pose.position.x = 0.1 * i
        m.pose.pose.position.y = 0.02 * i * i
        m.pose.pose.position.z = 1.0
        m.pose.pose.orientation.w = 1.0
        m.twist.twist.linear.x = 2.0
        bag.write("/odom", m, m.header.stamp)
    bag._file.flush()
    os._exit(0)  # No close: no index.


def reindex(source, target):
    shutil.copyfile(source, target)
    bag = rosbag.Bag(target, "a", allow_unindexed=True)
    for _ in bag.reindex():
        pass
    bag.close()


if __name__ == "__main__":
    if sys.argv[1] == "--reindex":
        reindex(sys.argv[2], sys.argv[3])
    else:
        record(sys.argv[1], sys.argv[2])
