#!/usr/bin/python3
"""Writes a ROS1 bag of the pose types eva reads that
tests/data/write_test_bag.py does not hold, for eva's tests, with Debian's
python3 rosbag module: 40 messages at 20 Hz from 50.0 s of a helix
p = (cos t, sin t, 0.1 t), yaw t, on
  /mocap/transform  geometry_msgs/TransformStamped
  /amcl_pose        geometry_msgs/PoseWithCovarianceStamped

usage: write_pose_types_bag.py OUT.bag
"""
import math
import sys

import genpy
import rosbag
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped

with rosbag.Bag(sys.argv[1], "w") as bag:
    for i in range(40):
        t = 0.05 * i
        stamp = genpy.Time(50) + genpy.Duration.from_sec(t)
        x, y, z = math.cos(t), math.sin(t), 0.1 * t
        qz, qw = math.sin(t / 2), math.cos(t / 2)
        tf = TransformStamped()
        tf.header.seq, tf.header.stamp, tf.header.frame_id = i, stamp, "world"
        tf.child_frame_id = "drone"
        tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = x, y, z
        tf.transform.rotation.z, tf.transform.rotation.w = qz, qw
        bag.write("/mocap/transform", tf, stamp)
        pose = PoseWithCovarianceStamped()
        pose.header.seq, pose.header.stamp, pose.header.frame_id = i, stamp, "map"
        pose.pose.pose.position.x, pose.pose.pose.position.y, pose.pose.pose.position.z = x, y, z
        pose.pose.pose.orientation.z, pose.pose.pose.orientation.w = qz, qw
        bag.write("/amcl_pose", pose, stamp)
