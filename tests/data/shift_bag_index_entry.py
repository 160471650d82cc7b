#!/usr/bin/python3
"""Copies a ROS1 bag, moving its first index entry one byte into its record.

Usage: shift_bag_index_entry.py IN.bag OUT.bag
Index data records (op 0x04) follow their chunk; their data is (u32 sec,
u32 nsec, u32 offset) per message, the offset into the chunk's uncompressed
bytes. rosbag parses a message record at that offset without checking it;
eva's reader must refuse the bag instead.
"""
import struct
import sys

data = bytearray(open(sys.argv[1], "rb").read())
at = len(b"#ROSBAG V2.0\n")
while at < len(data):
    (header_length,) = struct.unpack_from("<I", data, at)
    header = bytes(data[at + 4 : at + 4 + header_length])
    data_at = at + 8 + header_length
    (data_length,) = struct.unpack_from("<I", data, data_at - 4)
    fields, f = {}, 0
    while f < len(header):
        (n,) = struct.unpack_from("<I", header, f)
        name, _, value = header[f + 4 : f + 4 + n].partition(b"=")
        fields[name] = value
        f += 4 + n
    if fields.get(b"op") == b"\x04" and data_length >= 12:
        (offset,) = struct.unpack_from("<I", data, data_at + 8)
        struct.pack_into("<I", data, data_at + 8, offset + 1)
        open(sys.argv[2], "wb").write(bytes(data))
        sys.exit(0)
    at = data_at + data_length
sys.exit("no index data record in " + sys.argv[1])
