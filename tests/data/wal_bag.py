#!/usr/bin/python3
"""Copies a ROS 2 sqlite3 bag file into WAL journal mode, as rosbag2's
"resilient" storage preset records (Python's sqlite3, the same library).
With a count N, N more copies of its last message (later log times) are
written and the process exits without closing the database, so they stay
in the -wal file beside it, as when a recorder dies.

usage: wal_bag.py IN.db3 OUT.db3 [N]
"""
import os
import shutil
import sqlite3
import sys

shutil.copyfile(sys.argv[1], sys.argv[2])
db = sqlite3.connect(sys.argv[2])
db.execute("PRAGMA journal_mode = WAL")
db.close()
if len(sys.argv) > 3:
    db = sqlite3.connect(sys.argv[2])
    db.execute("PRAGMA wal_autocheckpoint = 0")
    topic, stamp, data = db.execute(
        "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp DESC LIMIT 1").fetchone()
    for k in range(int(sys.argv[3])):
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                   (topic, stamp + 1000 * (k + 1), data))
    db.commit()
    os._exit(0)  # Without closing: the messages stay in the -wal file.
