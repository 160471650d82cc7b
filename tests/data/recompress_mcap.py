#!/usr/bin/python3
"""Rewrites an MCAP file for eva's tests (mcap.dev/spec): every chunk
recompressed with lz4 (python3-lz4), zstd (python3-zstandard) or none, with
its CRC, and the summary section dropped, so that a reader must scan the data
section.

usage: recompress_mcap.py IN.mcap OUT.mcap lz4|zstd|none [--chunk] [--zstd-messages]

With --chunk, the schemas, channels and messages that lie outside chunks (a
file written without chunks, as eva writes them) are put into one chunk.
With --zstd-messages, each message's data is compressed into one zstd frame,
as rosbag2 records with --compression-mode message.
"""
import struct
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"


def string(b, o):
    n, = struct.unpack_from("<I", b, o)
    return b[o + 4:o + 4 + n].decode(), o + 4 + n


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


def decompress(raw, compression, size):
    if compression == "zstd":
        import zstandard
        return zstandard.ZstdDecompressor().decompress(raw, max_output_size=size)
    if compression == "lz4":
        import lz4.frame
        return lz4.frame.decompress(raw)
    return raw


def chunk(raw, start, end, compression):
    """A Chunk record's body holding the records `raw`."""
    if compression == "lz4":
        import lz4.frame
        packed = lz4.frame.compress(raw)
    elif compression == "zstd":
        import zstandard
        packed = zstandard.ZstdCompressor().compress(raw)
    else:
        packed, compression = raw, ""
    name = compression.encode()
    return (struct.pack("<QQQI", start, end, len(raw), zlib.crc32(raw)) +
            struct.pack("<I", len(name)) + name + struct.pack("<Q", len(packed)) + packed)


def message_compressed(body):
    """A Message record's body with its data in one zstd frame."""
    import zstandard
    header = 2 + 4 + 8 + 8  # channel id, sequence, log and publish times
    return body[:header] + zstandard.ZstdCompressor().compress(body[header:])


def messages_compressed(raw):
    """A chunk's records with every Message's data in one zstd frame."""
    out, o = bytearray(), 0
    while o < len(raw):
        op, n = struct.unpack_from("<BQ", raw, o)
        body = raw[o + 9:o + 9 + n]
        o += 9 + n
        out += record(op, message_compressed(body) if op == 0x05 else body)
    return bytes(out)


def main():
    src, dst, compression = sys.argv[1:4]
    chunk_loose = "--chunk" in sys.argv[4:]
    zstd_messages = "--zstd-messages" in sys.argv[4:]
    data = open(src, "rb").read()
    assert data[:8] == MAGIC
    out = bytearray(MAGIC)
    loose, times = bytearray(), []
    o = 8
    while True:
        op, n = struct.unpack_from("<BQ", data, o)
        body = data[o + 9:o + 9 + n]
        o += 9 + n
        if op == 0x0F:  # Data End
            break
        if op == 0x06:  # Chunk
            start, end, size, crc = struct.unpack_from("<QQQI", body, 0)
            old, p = string(body, 28)
            length, = struct.unpack_from("<Q", body, p)
            raw = decompress(body[p + 8:p + 8 + length], old, size)
            assert len(raw) == size and crc in (0, zlib.crc32(raw))
            if zstd_messages:
                raw = messages_compressed(raw)
            body = chunk(raw, start, end, compression)
        elif op == 0x05 and zstd_messages:
            body = message_compressed(body)
        if chunk_loose and op in (0x03, 0x04, 0x05):  # Schema, Channel, Message
            loose += record(op, body)
            if op == 0x05:
                times.append(struct.unpack_from("<Q", body, 6)[0])
            continue
        out += record(op, body)
    if loose:
        out += record(0x06, chunk(bytes(loose), min(times), max(times), compression))
    out += record(0x0F, struct.pack("<I", 0))  # Data End, no CRC
    out += record(0x02, struct.pack("<QQI", 0, 0, 0))  # Footer: no summary
    out += MAGIC
    open(dst, "wb").write(out)


if __name__ == "__main__":
    main()
