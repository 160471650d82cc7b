#!/usr/bin/python3
"""Copies a ROS 2 bag with a bulky topic added, as flight recordings have one
(a camera, a lidar), for eva's tests: /camera/image_raw, sensor_msgs/msg/Image
messages of MESSAGE_KB kilobytes (CDR, pseudo-random pixels) at even times
over the bag's span, MEGABYTES of them in all.

usage: add_bulk_topic.py IN OUT MEGABYTES [MESSAGE_KB] [--chunk-per-topic]

IN and OUT: both .db3 (sqlite3, a row per message) or both .mcap. An MCAP
copy is written the way rosbag2's MCAP storage writes (mcap.dev/spec): the
messages of all topics in log-time order in uncompressed chunks of at least
768 KiB with their CRCs, each followed by its message indexes, and a summary
of schemas, channels, statistics and chunk indexes (with their message index
offsets).
With --chunk-per-topic, each chunk holds one topic's messages (as writers
that buffer per channel do), so that a reader can skip the bulky chunks by
their index. MESSAGE_KB defaults to 256.
"""
import os
import random
import shutil
import sqlite3
import struct
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"
TOPIC = "/camera/image_raw"
TYPE = "sensor_msgs/msg/Image"
SCHEMA = (b"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
          b"uint8 is_bigendian\nuint32 step\nuint8[] data\n")
CHUNK_BYTES = 768 * 1024  # rosbag2's MCAP chunk size


def image(t_ns, size, rng):
    """A sensor_msgs/msg/Image in CDR (little-endian, XCDR1) of `size` pixels."""
    width = 256
    frame = b"camera\0"
    out = bytearray(b"\x00\x01\x00\x00")
    out += struct.pack("<iI", t_ns // 10**9, t_ns % 10**9)
    out += struct.pack("<I", len(frame)) + frame
    while len(out) % 4:
        out += b"\0"
    out += struct.pack("<II", size // width, width)
    out += struct.pack("<I", 5) + b"mono8\0"
    while len(out) % 4:
        out += b"\0"
    out += struct.pack("<BxxxI", 0, width)  # is_bigendian, then step aligned
    out += struct.pack("<I", size) + rng.randbytes(size)
    return bytes(out)


def bulk_times(first, last, count):
    step = (last - first) // max(count, 1)
    return [first + step // 2 + i * step for i in range(count)]


def add_to_sqlite(src, dst, count, size):
    shutil.copyfile(src, dst)
    db = sqlite3.connect(dst)
    first, last = db.execute("SELECT min(timestamp), max(timestamp) FROM messages").fetchone()
    columns = [r[1] for r in db.execute("PRAGMA table_info(topics)")]
    values = {"name": TOPIC, "type": TYPE, "serialization_format": "cdr",
              "offered_qos_profiles": "", "type_description_hash": ""}
    names = [c for c in columns if c in values]
    db.execute("INSERT INTO topics (%s) VALUES (%s)" %
               (", ".join(names), ", ".join("?" * len(names))), [values[c] for c in names])
    topic_id = db.execute("SELECT id FROM topics WHERE name = ?", (TOPIC,)).fetchone()[0]
    rng = random.Random(1)
    for t in bulk_times(first, last, count):
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                   (topic_id, t, image(t, size, rng)))
    db.commit()
    db.close()


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


def string(b, o):
    n, = struct.unpack_from("<I", b, o)
    return b[o + 4:o + 4 + n], o + 4 + n


def pack_string(s):
    return struct.pack("<I", len(s)) + s


def records(data, o, end):
    while o < end:
        op, n = struct.unpack_from("<BQ", data, o)
        yield op, data[o + 9:o + 9 + n]
        o += 9 + n


def read_mcap(path):
    """The header, schema and channel records, and the messages (channel id,
    log time, record body) of an MCAP file, chunks uncompressed or zstd."""
    data = open(path, "rb").read()
    assert data[:8] == MAGIC, "not an MCAP file"
    header, definitions, messages = None, [], []

    def walk(raw, o, end):
        nonlocal header
        for op, body in records(raw, o, end):
            if op == 0x01:
                header = body
            elif op in (0x03, 0x04):
                definitions.append((op, body))
            elif op == 0x05:
                channel, _, log_time = struct.unpack_from("<HIQ", body, 0)
                messages.append((log_time, channel, body))
            elif op == 0x06:
                size, = struct.unpack_from("<Q", body, 16)
                compression, p = string(body, 28)
                length, = struct.unpack_from("<Q", body, p)
                raw = body[p + 8:p + 8 + length]
                if compression == b"zstd":
                    import zstandard
                    raw = zstandard.ZstdDecompressor().decompress(raw, max_output_size=size)
                assert compression in (b"", b"zstd") and len(raw) == size
                walk(raw, 0, len(raw))
            elif op == 0x0F:
                return

    walk(data, 8, len(data) - 8)
    return header, definitions, messages


def write_mcap(dst, header, definitions, messages, chunk_per_topic):
    out = bytearray(MAGIC) + record(0x01, header)
    for op, body in definitions:
        out += record(op, body)
    chunk_indexes, counts = [], {}

    def flush(chunk):
        if not chunk:
            return
        raw, offsets = bytearray(), {}
        for log_time, channel, body in chunk:
            offsets.setdefault(channel, []).append((log_time, len(raw)))
            raw += record(0x05, body)
        start, end = chunk[0][0], chunk[-1][0]
        chunk_at = len(out)
        out.extend(record(0x06, struct.pack("<QQQI", start, end, len(raw), zlib.crc32(raw)) +
                          pack_string(b"") + struct.pack("<Q", len(raw)) + raw))
        chunk_length = len(out) - chunk_at
        index_offsets = bytearray()
        for channel, entries in sorted(offsets.items()):
            index_offsets += struct.pack("<HQ", channel, len(out))
            pairs = b"".join(struct.pack("<QQ", t, o) for t, o in entries)
            out.extend(record(0x07, struct.pack("<HI", channel, len(pairs)) + pairs))
        chunk_indexes.append(struct.pack("<QQQQ", start, end, chunk_at, chunk_length) +
                             pack_string(bytes(index_offsets)) +
                             struct.pack("<Q", len(out) - chunk_at - chunk_length) +
                             pack_string(b"") + struct.pack("<QQ", len(raw), len(raw)))

    pending = {}  # channel (or None: all) -> messages of the chunk being written
    for message in sorted(messages, key=lambda m: m[0]):
        counts[message[1]] = counts.get(message[1], 0) + 1
        key = message[1] if chunk_per_topic else None
        chunk = pending.setdefault(key, [])
        chunk.append(message)
        if sum(len(m[2]) for m in chunk) >= CHUNK_BYTES:
            flush(chunk)
            pending[key] = []
    for chunk in pending.values():
        flush(chunk)
    out += record(0x0F, struct.pack("<I", 0))  # Data End, no CRC
    summary_start = len(out)
    for op, body in definitions:
        out += record(op, body)
    times = [m[0] for m in messages]
    channel_counts = b"".join(struct.pack("<HQ", c, n) for c, n in sorted(counts.items()))
    schemas = len([d for d in definitions if d[0] == 0x03])
    channels = len([d for d in definitions if d[0] == 0x04])
    out += record(0x0B, struct.pack("<QHIIII", len(messages), schemas, channels, 0, 0,
                                    len(chunk_indexes)) +
                  struct.pack("<QQ", min(times), max(times)) + pack_string(channel_counts))
    for body in chunk_indexes:
        out += record(0x08, body)
    out += record(0x02, struct.pack("<QQI", summary_start, 0, 0))  # Footer, no CRC
    out += MAGIC
    open(dst, "wb").write(out)


def add_to_mcap(src, dst, count, size, chunk_per_topic):
    header, definitions, messages = read_mcap(src)
    def next_id(opcode):
        ids = [struct.unpack_from("<H", b, 0)[0] for op, b in definitions if op == opcode]
        return 1 + max(ids + [0])

    schema_id, channel_id = next_id(0x03), next_id(0x04)
    definitions.append((0x03, struct.pack("<H", schema_id) + pack_string(TYPE.encode()) +
                        pack_string(b"ros2msg") + pack_string(SCHEMA)))
    definitions.append((0x04, struct.pack("<HH", channel_id, schema_id) +
                        pack_string(TOPIC.encode()) + pack_string(b"cdr") + struct.pack("<I", 0)))
    times = [m[0] for m in messages]
    rng = random.Random(1)
    for i, t in enumerate(bulk_times(min(times), max(times), count)):
        body = struct.pack("<HIQQ", channel_id, i, t, t) + image(t, size, rng)
        messages.append((t, channel_id, body))
    write_mcap(dst, header, definitions, messages, chunk_per_topic)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) not in (3, 4) or os.path.splitext(args[0])[1] != os.path.splitext(args[1])[1]:
        sys.exit(__doc__)
    src, dst, megabytes = args[0], args[1], float(args[2])
    size = int(float(args[3]) * 1024) if len(args) > 3 else 256 * 1024
    count = max(1, int(megabytes * 2**20 / size))
    if src.endswith(".db3"):
        add_to_sqlite(src, dst, count, size)
    else:
        add_to_mcap(src, dst, count, size, "--chunk-per-topic" in sys.argv[1:])


if __name__ == "__main__":
    main()
