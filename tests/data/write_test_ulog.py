#!/usr/bin/python3
"""Writes a PX4 ULog file for eva's tests, from the published format
(docs.px4.io, "ULog File Format"), independently of eva's reader, with every
feature the reader must handle: the flag bits with appended data, formats
with nested types, arrays and padding, two instances of a topic, info,
multi-info, parameter and default-parameter messages, plain and tagged logged
strings, dropouts, sync messages and a topic subscribed and removed.

usage: write_test_ulog.py OUT.ulg EXPECTED_DIR

EXPECTED_DIR receives, per trajectory topic, what eva must read from it in
ENU (eva CSV: t,x,y,z,vx,vy,vz,qx,qy,qz,qw), computed here from the values
written (PX4's NED/FRD turned into ENU/FLU with rotation matrices), and
expected.json with the counts, info and strings.
"""
import json
import math
import os
import struct
import sys

NAN = float("nan")


def msg(kind, payload):
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def fmt(text):
    return msg("F", text.encode())


def key_value(kind, key, value_bytes, prefix=b""):
    k = key.encode()
    return msg(kind, prefix + struct.pack("<B", len(k)) + k + value_bytes)


def q_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def q_from_euler(roll, pitch, yaw):  # Z-Y-X, (w, x, y, z)
    qz = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
    qy = (math.cos(pitch / 2), 0.0, math.sin(pitch / 2), 0.0)
    qx = (math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0)
    return q_mul(qz, q_mul(qy, qx))


def q_matrix(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def matrix_q(m):  # Shepperd's method, w >= 0
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = (0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2
        q = ((m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s)
    elif m[1][1] > m[2][2]:
        s = math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2
        q = ((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s)
    else:
        s = math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2
        q = ((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s)
    return q if q[0] >= 0 else tuple(-c for c in q)


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


P = [[0, 1, 0], [1, 0, 0], [0, 0, -1]]  # NED -> ENU
B = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]  # FLU -> FRD


def to_enu(p, v, q):
    return mat_vec(P, p), mat_vec(P, v), matrix_q(mat_mul(mat_mul(P, q_matrix(q)), B))


def slerp(a, b, u):
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b, d = tuple(-c for c in b), -d
    if d > 0.9995:
        r = tuple(x + u * (y - x) for x, y in zip(a, b))
    else:
        th = math.acos(d)
        r = tuple((math.sin((1 - u) * th) * x + math.sin(u * th) * y) / math.sin(th)
                  for x, y in zip(a, b))
    n = math.sqrt(sum(c * c for c in r))
    return tuple(c / n for c in r)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def main():
    out, expected_dir = sys.argv[1], sys.argv[2]
    os.makedirs(expected_dir, exist_ok=True)
    start_us = 1_000_000
    defs = b""
    # Formats: nested types, arrays and padding, as PX4 writes them.
    defs += fmt("vehicle_local_position:uint64_t timestamp;float x;float y;float z;float vx;"
                "float vy;float vz;float heading;float[2] delta_xy;float delta_z;bool xy_valid;"
                "bool z_valid;bool v_xy_valid;bool v_z_valid;uint8_t xy_reset_counter;"
                "uint8_t z_reset_counter;uint8_t[2] _padding0;")
    defs += fmt("vehicle_attitude:uint64_t timestamp;float[4] q;uint8_t[4] _padding0;")
    defs += fmt("vehicle_odometry:uint64_t timestamp;uint64_t timestamp_sample;"
                "uint8_t pose_frame;float[3] position;float[4] q;uint8_t velocity_frame;"
                "float[3] velocity;uint8_t reset_counter;uint8_t[1] _padding0;")
    defs += fmt("vehicle_local_position_setpoint:uint64_t timestamp;float x;float y;float z;"
                "float yaw;float vx;float vy;float vz;float[3] acceleration;")
    defs += fmt("position_setpoint:uint64_t timestamp;double lat;double lon;float[3] v;"
                "bool valid;uint8_t type;uint8_t[6] _padding0;")
    defs += fmt("position_setpoint_triplet:uint64_t timestamp;position_setpoint previous;"
                "position_setpoint current;position_setpoint next;")
    defs += key_value("I", "char[9] sys_name", b"eva-test\0")
    defs += key_value("I", "char[40] ver_sw", b"write_test_ulog.py".ljust(40, b"\0"))
    defs += key_value("I", "int32_t ver_sw_release", struct.pack("<i", 17040128))
    defs += key_value("I", "float battery_v", struct.pack("<f", 16.5))
    defs += key_value("M", "char[6] perf_top", b"line1\n", prefix=b"\0")
    defs += key_value("M", "char[6] perf_top", b"line2\n", prefix=b"\1")
    defs += key_value("P", "float MPC_XY_VEL_MAX", struct.pack("<f", 12.0))
    defs += key_value("P", "int32_t SYS_AUTOSTART", struct.pack("<i", 4001))
    defs += key_value("Q", "float MPC_XY_VEL_MAX", struct.pack("<f", 10.0), prefix=b"\1")

    data = []  # (timestamp_us, bytes), written in time order
    ids = {"vehicle_local_position": 0, "vehicle_attitude": 1, "odom0": 2, "odom1": 3,
           "vehicle_local_position_setpoint": 4, "position_setpoint_triplet": 5,
           "vehicle_local_position:1": 6}

    def add(multi, name, msg_id):
        return msg("A", struct.pack("<BH", multi, msg_id) + name.encode())

    subscriptions = (add(0, "vehicle_local_position", 0) + add(0, "vehicle_attitude", 1) +
                     add(0, "vehicle_odometry", 2) + add(1, "vehicle_odometry", 3) +
                     add(0, "vehicle_local_position_setpoint", 4) +
                     add(0, "position_setpoint_triplet", 5) +
                     add(1, "vehicle_local_position", 6))

    def d(msg_id, payload):
        return msg("D", struct.pack("<H", msg_id) + payload)

    def ned_state(t):  # position, velocity (NED) and attitude at t (s)
        p = (2.0 * math.cos(0.5 * t), 3.0 * math.sin(0.5 * t), -1.5 - 0.1 * t)
        v = (-1.0 * math.sin(0.5 * t), 1.5 * math.cos(0.5 * t), -0.1)
        q = q_from_euler(0.1 * math.sin(t), -0.05 * t, 0.4 * t - 1.0)
        return p, v, q

    rows = {"vehicle_local_position": [], "vehicle_local_position_ned": [], "odom0": [],
            "odom1": [], "vehicle_local_position_setpoint": []}
    # Samples are written without their trailing padding, as PX4's logger
    # writes them, except the attitude's (readers accept both).
    # Attitude at 50 Hz, 3 ms before each position stamp pair: slerp matters.
    att = []
    for k in range(0, 260):
        t_us = start_us + 17_000 + k * 20_000
        _, _, q = ned_state((t_us - start_us) * 1e-6)
        q = tuple(f32(c) for c in q)
        att.append((t_us, q))
        data.append((t_us, d(1, struct.pack("<Q4f4x", t_us, *q))))

    def att_at(t_us):
        if t_us <= att[0][0]:
            return att[0][1]
        if t_us >= att[-1][0]:
            return att[-1][1]
        for (ta, qa), (tb, qb) in zip(att, att[1:]):
            if ta <= t_us <= tb:
                return slerp(qa, qb, (t_us - ta) / (tb - ta))

    # The estimator's flags and resets, as PX4's EKF sets them: no horizontal
    # fix for the first three samples (xy_valid false; their xy reset at the
    # fix, k = 3, is before the first kept sample), a horizontal reset at
    # k = 30 and a vertical one at k = 40 (the position jumps by delta_xy,
    # delta_z from there on), and z_valid false at k = 45. Invalid samples
    # are not in the expected rows.
    resets = []
    invalid = 0
    odometry_resets = []  # vehicle_odometry:0's, times (s)

    def local_position(k, t_us):  # the sample's bytes, and whether it is valid
        nonlocal invalid
        t = (t_us - start_us) * 1e-6
        p, v, _ = ned_state(t)
        shift = [-0.3 if k >= 30 else 0.0, 0.2 if k >= 30 else 0.0, -0.1 if k >= 40 else 0.0]
        p = [f32(c + s) for c, s in zip(p, shift)]
        v = [f32(c) for c in v]
        xy_valid, z_valid = k >= 3, k != 45
        xy_counter = 0 if k < 3 else 1 if k < 30 else 2
        z_counter = 0 if k < 40 else 1
        delta_xy = (5.0, -2.0) if k == 3 else (-0.3, 0.2) if k >= 30 else (0.0, 0.0)
        delta_z = -0.1 if k >= 40 else 0.0
        if k in (30, 40):
            delta = (f32(delta_xy[0]), f32(delta_xy[1]), 0.0) if k == 30 else (0.0, 0.0, delta_z)
            resets.append({"t_s": t_us * 1e-6, "axes": "xy" if k == 30 else "z",
                           "delta_m": mat_vec(P, delta)})
        invalid += not (xy_valid and z_valid)
        payload = struct.pack("<Q7f3f4?2B", t_us, *p, *v, 0.4 * t - 1.0, *delta_xy, delta_z,
                              xy_valid, z_valid, True, True, xy_counter, z_counter)
        return p, v, payload, xy_valid and z_valid

    for k in range(50):  # 10 Hz, 5 s
        t_us = start_us + 20_000 + k * 100_000
        t = (t_us - start_us) * 1e-6
        _, _, q = ned_state(t)
        p, v, payload, valid = local_position(k, t_us)
        data.append((t_us, d(0, payload)))
        qa = att_at(t_us)
        pe, ve, qe = to_enu(p, v, qa)
        if valid:
            rows["vehicle_local_position"].append((t_us * 1e-6, pe, ve, qe))
            rows["vehicle_local_position_ned"].append((t_us * 1e-6, p, v, qa))
        local = p  # The setpoints follow the resets, as PX4 shifts them.
        p, v, _ = ned_state(t)  # The odometry: without the resets.
        p = [f32(c) for c in p]
        v = [f32(c) for c in v]
        # Odometry, instance 0 with the velocity in NED (frame 1) and a reset
        # (reset_counter 0 -> 1 at k = 20), instance 1 with it in the body
        # frame FRD (frame 3), an offset position and no reset.
        qo = tuple(f32(c) for c in q)
        data.append((t_us + 1, d(2, struct.pack("<QQB3f4fB3fB", t_us + 1, t_us, 1, *p, *qo, 1,
                                                *v, 0 if k < 20 else 1))))
        if k == 20:
            odometry_resets.append((t_us + 1) * 1e-6)
        r = q_matrix(qo)
        v_body = [f32(sum(r[j][i] * v[j] for j in range(3))) for i in range(3)]
        p1 = [f32(c + 10.0) for c in p]
        data.append((t_us + 2, d(3, struct.pack("<QQB3f4fB3fB", t_us + 2, t_us, 1, *p1, *qo, 3,
                                                *v_body, 3))))
        rows["odom0"].append(((t_us + 1) * 1e-6, *to_enu(p, v, qo)))
        v_world = mat_vec(r, v_body)
        rows["odom1"].append(((t_us + 2) * 1e-6, *to_enu(p1, v_world, qo)))
        # Setpoints at 5 Hz; the first three in velocity control (x, y NaN:
        # PX4's "not set").
        if k % 2 == 0:
            ts = t_us + 3
            sp = [NAN, NAN, local[2]] if k < 6 else local
            data.append((ts, d(4, struct.pack("<Q10f", ts, *sp, 0.0, *v, 0.0, 0.0, 0.0))))
            if k >= 6:
                rows["vehicle_local_position_setpoint"].append(
                    (ts * 1e-6, *to_enu(sp, v, att_at(ts))))
        if k % 10 == 0:
            sp = struct.pack("<Qdd3f?B6x", t_us, 47.0, 8.0, 1.0, 2.0, 3.0, True, 3)
            data.append((t_us + 4, d(5, struct.pack("<Q", t_us + 4) + sp + sp + sp)))
    # A second estimator's local position (instance 1), 10 samples, every
    # position valid, its horizontal velocity marked invalid at one (v_xy_valid
    # false at k = 4): the velocity is not read as logged unless kept.
    rows["vehicle_local_position_1"] = []
    for k in range(10):
        t_us = start_us + 20_005 + k * 100_000
        p, v, _ = ned_state((t_us - start_us) * 1e-6)
        p = [f32(c) for c in p]
        v = [f32(c) for c in v]
        data.append((t_us, d(6, struct.pack("<Q7f3f4?2B", t_us, *p, *v, 0.0, 0.0, 0.0, 0.0, True,
                                            True, k != 4, True, 0, 0))))
        rows["vehicle_local_position_1"].append((t_us * 1e-6, *to_enu(p, v, att_at(t_us))))
    data.sort(key=lambda x: x[0])

    body = b""
    strings = []
    dropouts = []
    for i, (t_us, m) in enumerate(data):
        body += m
        if i == 40:
            body += msg("L", struct.pack("<BQ", ord("6"), t_us) + b"Takeoff detected")
            strings.append({"level": "INFO", "t_us": t_us, "text": "Takeoff detected"})
        if i == 100:
            body += msg("C", struct.pack("<BHQ", ord("4"), 7, t_us) + b"low battery")
            strings.append({"level": "WARNING", "t_us": t_us, "text": "low battery", "tag": 7})
        if i == 120:
            body += msg("O", struct.pack("<H", 35))
            dropouts.append(35)
        if i == 200:
            body += msg("S", bytes([0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12]))
            body += msg("P", struct.pack("<B", 19) + b"float MPC_XY_VEL_MAX" + struct.pack(
                "<f", 8.0))
    # The triplet is removed at the end: its samples stay.
    body += msg("R", struct.pack("<H", 5))

    header = b"ULog\x01\x12\x35" + struct.pack("<BQ", 1, start_us)
    flag_len = 3 + 40
    before_appended = len(header) + flag_len + len(defs) + len(subscriptions) + len(body)
    # Appended data: one more position sample, written after the log was
    # closed (at the offset the flag bits give).
    t_us = start_us + 20_000 + 50 * 100_000
    p, v, payload, _ = local_position(50, t_us)
    appended = d(0, payload)
    qa = att_at(t_us)
    rows["vehicle_local_position"].append((t_us * 1e-6, *to_enu(p, v, qa)))
    rows["vehicle_local_position_ned"].append((t_us * 1e-6, p, v, qa))
    flags = msg("B", bytes(8) + bytes([1] + [0] * 7) + struct.pack("<3Q", before_appended, 0, 0))
    assert len(flags) == flag_len
    with open(out, "wb") as f:
        f.write(header + flags + defs + subscriptions + body + appended)

    for name, rs in rows.items():
        with open(os.path.join(expected_dir, name + ".csv"), "w") as f:
            f.write("t,x,y,z,vx,vy,vz,qx,qy,qz,qw\n")
            for t, p, v, q in rs:
                f.write(",".join(repr(float(c)) for c in (t, *p, *v, q[1], q[2], q[3], q[0])) +
                        "\n")
    counts = {"vehicle_local_position": 51, "vehicle_attitude": 260, "vehicle_odometry:0": 50,
              "vehicle_odometry:1": 50, "vehicle_local_position_setpoint": 25,
              "position_setpoint_triplet": 5, "vehicle_local_position:1": 10}
    info = {"sys_name": "eva-test", "ver_sw": "write_test_ulog.py", "ver_sw_release": "17040128",
            "battery_v": "16.5"}
    with open(os.path.join(expected_dir, "expected.json"), "w") as f:
        json.dump({"counts": counts, "info": info, "strings": strings, "dropouts_ms": dropouts,
                   "parameters": 2, "changed_parameters": 1, "default_parameters": 1,
                   "perf_top_messages": 2, "start_us": start_us,
                   "invalid_samples": invalid, "estimator_resets": resets,
                   "odometry_resets": odometry_resets,
                   "last_us": max(t_us, data[-1][0])}, f, indent=1)


if __name__ == "__main__":
    main()
