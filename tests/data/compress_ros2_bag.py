#!/usr/bin/python3
"""Copies a ROS 2 bag folder for eva's tests, compressed as rosbag2's zstd
plugin compresses one (python3-zstandard, one frame with its content size,
as ZSTD_compress writes it):

  file     each storage file whole into "<file>.zstd" (compression_mode FILE;
           the storage file itself is not kept)
  message  each message's data in the sqlite3 files (compression_mode MESSAGE)

metadata.yaml gets compression_format zstd, the mode, and (file) the
compressed names in relative_file_paths and files.

usage: compress_ros2_bag.py IN_FOLDER OUT_FOLDER file|message
"""
import os
import shutil
import sqlite3
import sys

import yaml
import zstandard


def main(source, target, mode):
    shutil.copytree(source, target)
    meta_path = os.path.join(target, "metadata.yaml")
    with open(meta_path) as f:
        meta = yaml.safe_load(f)
    info = meta["rosbag2_bagfile_information"]
    compressor = zstandard.ZstdCompressor()
    names = info["relative_file_paths"]
    if mode == "file":
        for name in names:
            path = os.path.join(target, name)
            with open(path, "rb") as f:
                data = f.read()
            with open(path + ".zstd", "wb") as f:
                f.write(compressor.compress(data))
            os.remove(path)
        info["relative_file_paths"] = [n + ".zstd" for n in names]
        for entry in info.get("files", []):
            entry["path"] += ".zstd"
    elif mode == "message":
        for name in names:
            db = sqlite3.connect(os.path.join(target, name))
            rows = db.execute("SELECT id, data FROM messages").fetchall()
            for row_id, data in rows:
                db.execute("UPDATE messages SET data = ? WHERE id = ?",
                           (compressor.compress(data), row_id))
            db.commit()
            db.close()
    else:
        sys.exit("mode must be file or message")
    info["compression_format"] = "zstd"
    info["compression_mode"] = mode.upper()
    with open(meta_path, "w") as f:
        yaml.safe_dump(meta, f)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
