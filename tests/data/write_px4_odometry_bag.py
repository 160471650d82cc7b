#!/usr/bin/python3
"""Writes a ROS 2 sqlite3 bag (.db3, the storage of ROS 2 Humble, which PX4's
ROS 2 guide uses) of px4_msgs/msg/VehicleOdometry messages on
/fmu/out/vehicle_odometry, as PX4's uXRCE-DDS bridge publishes them, for
eva's tests: each message encoded here in plain little-endian CDR (XCDR1:
a 4-byte encapsulation header, each field aligned to its size) in the field
order of PX4 v1.14's msg/VehicleOdometry.msg.

usage: write_px4_odometry_bag.py IN.csv OUT.db3 ned|body [NAN_AFTER [RESETS]]

IN.csv: eva's CSV (t, x, y, z, vx, vy, vz, ..., qx, qy, qz, qw; `eva log
convert flight.ulg IN.csv --frame ned` writes one) in PX4's frames: NED,
the attitude FRD body to NED. `ned` writes the velocity as given
(velocity_frame 1), `body` rotated into the body frame (velocity_frame 3).
NAN_AFTER: after that many samples, one message whose position is NaN (PX4's
estimate before its first fix). RESETS: comma-separated sample numbers
(from 0) at which the estimator resets: reset_counter counts up from 254 by
one at each, wrapping at 256 as PX4's uint8 does (the NaN message has the
count of the sample after it). The stamps are t in microseconds; log times
(the ROS clock) are those in ns plus 1.7e18.
"""
import csv
import math
import sqlite3
import struct
import sys


class Cdr:
    def __init__(self):
        self.data = bytearray()

    def put(self, fmt, *values):
        size = struct.calcsize("<" + fmt[-1])
        self.data += b"\0" * (-len(self.data) % size)  # Align to the field's size.
        self.data += struct.pack("<" + fmt, *values)


def rotate_into_body(q, v):
    """R(q)^T v for q = (w, x, y, z), the body-to-NED rotation."""
    w, x, y, z = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][j] * v[i] for i in range(3)) for j in range(3)]


def message(t_us, position, q, velocity, velocity_frame, reset_counter):
    c = Cdr()
    c.put("Q", t_us)  # timestamp
    c.put("Q", t_us)  # timestamp_sample
    c.put("B", 1)  # pose_frame: NED
    c.put("3f", *position)
    c.put("4f", *q)
    c.put("B", velocity_frame)
    c.put("3f", *velocity)
    c.put("3f", 0.0, 0.0, 0.0)  # angular_velocity
    for _ in range(3):  # position, orientation and velocity variances
        c.put("3f", 0.01, 0.01, 0.01)
    c.put("B", reset_counter)
    c.put("b", 100)  # quality
    return b"\x00\x01\x00\x00" + bytes(c.data)


def main(source, target, mode, nan_after=-1, resets=""):
    offset_ns = 1_700_000_000_000_000_000
    nan_after = int(nan_after)
    resets = [int(n) for n in resets.split(",") if n]

    def counter(n):
        return (254 + sum(1 for r in resets if r <= n)) % 256
    db = sqlite3.connect(target)
    db.executescript("""
        CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                            serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
        CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                              timestamp INTEGER NOT NULL, data BLOB NOT NULL);
        CREATE INDEX timestamp_idx ON messages (timestamp ASC);
    """)
    db.execute("INSERT INTO topics VALUES (1, '/fmu/out/vehicle_odometry', "
               "'px4_msgs/msg/VehicleOdometry', 'cdr', '')")
    rows = list(csv.reader(open(source)))
    column = {name: i for i, name in enumerate(rows[0])}
    for n, row in enumerate(rows[1:]):
        value = lambda *names: [float(row[column[name]]) for name in names]
        t_us = round(float(row[column["t"]]) * 1e6)
        position, velocity = value("x", "y", "z"), value("vx", "vy", "vz")
        q = value("qw", "qx", "qy", "qz")
        if mode == "body":
            data = message(t_us, position, q, rotate_into_body(q, velocity), 3, counter(n))
        else:
            data = message(t_us, position, q, velocity, 1, counter(n))
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (1, ?, ?)",
                   (t_us * 1000 + offset_ns, data))
        if n + 1 == nan_after:
            t_us += 1
            db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (1, ?, ?)",
                       (t_us * 1000 + offset_ns,
                        message(t_us, [math.nan] * 3, [1, 0, 0, 0], [0] * 3, 1, counter(n + 1))))
    db.commit()


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
