#!/usr/bin/python3
"""Converts a ROS1 bag into an MCAP file of ros1-encoded messages, as the
mcap CLI's `mcap convert` and Foxglove do (mcap.dev/spec, profile "ros1"):
each connection's type as a Schema (encoding "ros1msg", the message
definition from the bag's connection header), each topic as a Channel
(message encoding "ros1"), and every message's bytes as rospy serialized
them, read raw by Debian's python3 rosbag module, at its bag time. Chunks
and summary as tests/data/add_bulk_topic.py writes them.

usage: bag_to_mcap.py IN.bag OUT.mcap
"""
import struct
import sys

import rosbag

from add_bulk_topic import pack_string, write_mcap

src, dst = sys.argv[1:3]
bag = rosbag.Bag(src)
schemas, channels, definitions, messages = {}, {}, [], []
for connection in bag._connections.values():
    header = connection.header
    if connection.datatype not in schemas:
        schemas[connection.datatype] = len(schemas) + 1
        definitions.append((0x03, struct.pack("<H", schemas[connection.datatype]) +
                            pack_string(connection.datatype.encode()) + pack_string(b"ros1msg") +
                            pack_string(header["message_definition"])))
    if connection.topic not in channels:
        channels[connection.topic] = len(channels) + 1
        metadata = pack_string(b"md5sum") + pack_string(header["md5sum"])
        definitions.append((0x04, struct.pack("<HH", channels[connection.topic],
                                              schemas[connection.datatype]) +
                            pack_string(connection.topic.encode()) + pack_string(b"ros1") +
                            pack_string(metadata)))
for sequence, (topic, raw, t) in enumerate(bag.read_messages(raw=True)):
    log_time = t.to_nsec()
    channel = channels[topic]
    messages.append((log_time, channel,
                     struct.pack("<HIQQ", channel, sequence, log_time, log_time) + raw[1]))
write_mcap(dst, pack_string(b"ros1") + pack_string(b"eva tests/data/bag_to_mcap.py"), definitions,
           messages, False)
