#!/usr/bin/python3
"""Copies a ROS1 bag with Debian's python3 rosbag module, its /tf as tf1
recorded it (the TUM RGB-D dataset's bags): messages of type tf/tfMessage
(tf2_msgs/TFMessage's definition and MD5 under tf1's name) whose frame ids
have a leading slash ("/odom"). /tf_static is copied as it is, so the two
spellings meet in one TF tree.

usage: slash_tf_frames.py IN.bag OUT.bag
"""
import sys

import rosbag
from tf2_msgs.msg import TFMessage


class Tf1Message(TFMessage):
    _type = "tf/tfMessage"


with rosbag.Bag(sys.argv[1]) as source, rosbag.Bag(sys.argv[2], "w") as target:
    for topic, message, stamp in source.read_messages():
        if topic == "/tf":
            for transform in message.transforms:
                transform.header.frame_id = "/" + transform.header.frame_id
                transform.child_frame_id = "/" + transform.child_frame_id
            message = Tf1Message(transforms=message.transforms)
        target.write(topic, message, stamp)
