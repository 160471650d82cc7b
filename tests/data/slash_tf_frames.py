#!/usr/bin/python3
"""Copies a ROS1 bag with Debian's python3 rosbag module, giving the frame
ids of its /tf transforms a leading slash ("/odom"), as tf1 wrote them (the
TUM RGB-D dataset's bags have "/world", "/kinect", ...); /tf_static is
copied as it is, so the two spellings meet in one TF tree.

usage: slash_tf_frames.py IN.bag OUT.bag
"""
import sys

import rosbag

with rosbag.Bag(sys.argv[1]) as source, rosbag.Bag(sys.argv[2], "w") as target:
    for topic, message, stamp in source.read_messages():
        if topic == "/tf":
            for transform in message.transforms:
                transform.header.frame_id = "/" + transform.header.frame_id
                transform.child_frame_id = "/" + transform.child_frame_id
        target.write(topic, message, stamp)
