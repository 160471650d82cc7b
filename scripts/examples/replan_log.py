#!/usr/bin/env python3
"""eva from Python: replan a logged flight along its route, compare, plot.

    PYTHONPATH=build/python /usr/bin/python3 scripts/examples/replan_log.py \
        [MAP_OR_SCENARIO LOG] [--out DIR]

Defaults to the flight eva logged in datasets/flights/forest-0.16-seed1 (its
scenario and flight.bag). Loads the log, flies the EVA planner along the
logged route in closed loop (quadrotor, range sensing), compares the re-flight
with the log (no alignment: same world frame), prints the figures and writes
DIR/replan_log.png: the top view of both paths over the map's obstacles, and
the distance between them over time.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import eva  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
FLIGHT = os.path.join(ROOT, "datasets", "flights", "forest-0.16-seed1")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map", nargs="?", default=os.path.join(FLIGHT, "forest.yaml"))
    parser.add_argument("log", nargs="?", default=os.path.join(FLIGHT, "flight.bag"))
    parser.add_argument("--out", default="out/python")
    args = parser.parse_args()
    try:
        logged, meta = eva.read_log(args.log)
        world = eva.load_map(args.map, inflate=0.0)
        flight = eva.fly(args.map, route=logged, vehicle={"kind": "quadrotor"},
                         sensing={"mode": "range"})
        result = eva.compare(logged, flight.trajectory, align="none", max_dt=0.02)
    except eva.Error as e:
        print(f"replan_log.py: {e}", file=sys.stderr)
        return 2
    s = flight.summary
    print(f"log: {meta['path']} ({meta['format']}, topic {meta['topic'] or '-'}), "
          f"{len(logged)} samples over {logged['t'][-1] - logged['t'][0]:.1f} s")
    print(f"re-flight along its route: {s['outcome']}, {s['flight_time_s']:.2f} s, "
          f"{s['path_length_m']:.1f} m, mean {s['mean_speed_mps']:.2f} m/s, "
          f"clearance {s['min_clearance_m']:.2f} m, {s['mpcc_solves']} plans")
    e = result["position_error_m"]
    print(f"re-flight vs log ({result['matched']} pairs in time): RMSE {e['rmse']:.3f} m, "
          f"max {e['max']:.3f} m")

    os.makedirs(args.out, exist_ok=True)
    fig, (top, error) = plt.subplots(2, 1, figsize=(9, 6), gridspec_kw={"height_ratios": [2, 1]})
    occupied = np.argwhere(world.occupancy.any(axis=2))
    centres = world.spec["origin"][:2] + (occupied + 0.5) * world.spec["resolution"]
    top.scatter(centres[:, 0], centres[:, 1], s=1, c="0.6", marker="s", label="obstacles")
    top.plot(logged["p"][:, 0], logged["p"][:, 1], label="logged")
    flown = flight.trajectory["p"]
    top.plot(flown[:, 0], flown[:, 1], label="EVA along the logged route")
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.legend(loc="lower center", bbox_to_anchor=(0.5, 1.02), ncol=3)
    error.plot(result["t"] - result["t"][0], result["errors"])
    error.set_xlabel("t (s)")
    error.set_ylabel("to the log at the same t (m)")
    fig.tight_layout()
    path = os.path.join(args.out, "replan_log.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
