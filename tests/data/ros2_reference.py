#!/usr/bin/python3
"""An independent reader of ROS 2 bags for eva's tests: MCAP files (the
records of the published specification, mcap.dev/spec; chunks compressed
with zstd or lz4 through Debian's python3-zstandard and python3-lz4) and
sqlite3 .db3 files (Python's sqlite3), with CDR decoding of
nav_msgs/msg/Odometry and geometry_msgs/msg/PoseWithCovarianceStamped.

usage: ros2_reference.py BAG TOPIC odometry|pose OUT.csv

An MCAP file cut short (a recording whose writer was killed) is read up to
its first record cut short; of a chunk cut short, the records whole in what
its compressed bytes decompress to (streaming decompressors, which stop at
the last whole block).

Writes the topic's messages in log-time order as CSV with the header's stamp,
the pose and, for odometry, the twist's linear velocity rotated from the
child frame into the world: t,x,y,z,qx,qy,qz,qw,vx,vy,vz.
"""
import sqlite3
import struct
import sys


def mcap_messages(path, topic):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89MCAP0\r\n", "not an MCAP file"
    channels = {}
    out = []

    def string(b, o):
        n, = struct.unpack_from("<I", b, o)
        return b[o + 4:o + 4 + n].decode(), o + 4 + n

    def records(b):
        o = 0
        while o + 9 <= len(b):
            op, n = struct.unpack_from("<BQ", b, o)
            if o + 9 + n > len(b):  # Cut short: a chunk's whole records, then the end.
                if op == 0x06:
                    yield op, b[o + 9:], True
                return
            yield op, b[o + 9:o + 9 + n], False
            o += 9 + n

    def visit(b):
        for op, body, cut in records(b):
            if op == 0x04:  # Channel
                cid, _ = struct.unpack_from("<HH", body, 0)
                name, _ = string(body, 4)
                channels[cid] = name
            elif op == 0x05:  # Message
                cid, _, log_time, _ = struct.unpack_from("<HIQQ", body, 0)
                if channels.get(cid) == topic:
                    out.append((log_time, body[22:]))
            elif op == 0x06:  # Chunk
                if cut and len(body) < 40:
                    return True
                _, _, size, _ = struct.unpack_from("<QQQI", body, 0)
                compression, o = string(body, 28)
                n, = struct.unpack_from("<Q", body, o)
                raw = body[o + 8:o + 8 + n]
                if compression == "zstd":
                    import zstandard
                    if cut:
                        raw = zstandard.ZstdDecompressor().decompressobj().decompress(raw)
                    else:
                        raw = zstandard.ZstdDecompressor().decompress(raw, max_output_size=size)
                elif compression == "lz4":
                    import lz4.frame
                    if cut:
                        raw = lz4.frame.LZ4FrameDecompressor().decompress(raw)
                    else:
                        raw = lz4.frame.decompress(raw)
                visit(raw)
            elif op == 0x0F:  # Data End: the summary section follows
                return True
        return False

    visit(data[8:])
    out.sort(key=lambda m: m[0])
    return [m for _, m in out]


def db3_messages(path, topic):
    db = sqlite3.connect(path)
    rows = db.execute(
        "SELECT messages.data FROM messages JOIN topics ON messages.topic_id = topics.id "
        "WHERE topics.name = ? ORDER BY messages.timestamp", (topic,)).fetchall()
    return [bytes(r[0]) for r in rows]


class Cdr:
    def __init__(self, b):
        assert b[1] == 1, "only little-endian CDR"
        self.b, self.o = b[4:], 0

    def align(self, n):
        self.o = (self.o + n - 1) // n * n

    def u32(self):
        self.align(4)
        v, = struct.unpack_from("<I", self.b, self.o)
        self.o += 4
        return v

    def i32(self):
        self.align(4)
        v, = struct.unpack_from("<i", self.b, self.o)
        self.o += 4
        return v

    def f64(self, n):
        self.align(8)
        v = struct.unpack_from("<%dd" % n, self.b, self.o)
        self.o += 8 * n
        return v

    def string(self):
        n = self.u32()
        s = self.b[self.o:self.o + n]
        self.o += n
        return s


def rotate(q, v):  # q = (x, y, z, w)
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][k] * v[k] for k in range(3)) for i in range(3)]


def decode(b, odometry):
    c = Cdr(b)
    sec, nsec = c.i32(), c.u32()
    c.string()  # frame_id
    if odometry:
        c.string()  # child_frame_id
    p = c.f64(3)
    q = c.f64(4)  # x, y, z, w
    c.f64(36)
    v = [0.0, 0.0, 0.0]
    if odometry:
        n = sum(e * e for e in q) ** 0.5
        v = rotate([e / n for e in q], c.f64(3))
    return (sec + 1e-9 * nsec, *p, *q, *v)


def main():
    path, topic, kind, out = sys.argv[1:5]
    odometry = kind == "odometry"
    messages = mcap_messages(path, topic) if path.endswith(".mcap") else db3_messages(path, topic)
    with open(out, "w") as f:
        f.write("t,x,y,z,qx,qy,qz,qw,vx,vy,vz\n")
        for m in messages:
            f.write(",".join(repr(float(e)) for e in decode(m, odometry)) + "\n")


if __name__ == "__main__":
    main()
