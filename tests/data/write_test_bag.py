#!/usr/bin/python3
"""Writes a ROS1 bag with Debian's python3 rosbag module, for eva's tests.

Usage: write_test_bag.py OUT.bag [COMPRESSION]
COMPRESSION: none (default), bz2 or lz4 (how the chunks are stored).
Topics:
  /vicon/odom   nav_msgs/Odometry, 50 messages at 20 Hz: p = (t, 2t, 0.5), yaw
                pi/2 (so the body-frame twist (2, -1, 0) is (1, 2, 0) in the
                world), stamps from 100.0 s
  /other/odom   nav_msgs/Odometry, 3 messages (a second odometry topic)
  /uav/pose     geometry_msgs/PoseStamped, 30 messages at 10 Hz: p = (t^2, 0, 1)
  /uav/twist    geometry_msgs/TwistStamped at the same stamps: v = (2t, 0, 0)
  groundtruth   geometry_msgs/PoseStamped, 5 messages at 1 Hz: p = (t, 0, 1); a
                relative name, which ROS resolves to /groundtruth
  /chatter      std_msgs/String
"""
import math
import sys

import rosbag
import rospy
from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import String

bag = rosbag.Bag(sys.argv[1], "w", compression=sys.argv[2] if len(sys.argv) > 2 else "none")
try:
    for i in range(50):
        t = 0.05 * i
        m = Odometry()
        m.header.stamp = rospy.Time.from_sec(100.0 + t)
        m.header.frame_id = "world"
        m.child_frame_id = "base_link"
        m.pose.pose.position.x = t
        m.pose.pose.position.y = 2 * t
        m.pose.pose.position.z = 0.5
        m.pose.pose.orientation.z = math.sin(math.pi / 4)
        m.pose.pose.orientation.w = math.cos(math.pi / 4)
        m.twist.twist.linear.x = 2.0
        m.twist.twist.linear.y = -1.0
        bag.write("/vicon/odom", m, m.header.stamp)
    for i in range(3):
        m = Odometry()
        m.header.stamp = rospy.Time.from_sec(100.0 + i)
        m.pose.pose.orientation.w = 1.0
        bag.write("/other/odom", m, m.header.stamp)
    for i in range(30):
        t = 0.1 * i
        stamp = rospy.Time.from_sec(200.0 + t)
        p = PoseStamped()
        p.header.stamp = stamp
        p.pose.position.x = t * t
        p.pose.position.z = 1.0
        p.pose.orientation.w = 1.0
        bag.write("/uav/pose", p, stamp)
        v = TwistStamped()
        v.header.stamp = stamp
        v.twist.linear.x = 2 * t
        bag.write("/uav/twist", v, stamp)
    for i in range(5):
        p = PoseStamped()
        p.header.stamp = rospy.Time.from_sec(300.0 + i)
        p.pose.position.x = float(i)
        p.pose.position.z = 1.0
        p.pose.orientation.w = 1.0
        bag.write("groundtruth", p, p.header.stamp)
    bag.write("/chatter", String(data="hello"), rospy.Time.from_sec(100.0))
finally:
    bag.close()
