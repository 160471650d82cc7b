#!/usr/bin/python3
"""Plots of an eva flight directory (eva fly --plot, or by hand).

usage: plot_flight.py FLIGHT_DIR [MAP.pcd]
writes FLIGHT_DIR/plots/top_view_speed.png (the map's obstacles near the
flight's height, the planned references, the flown path coloured by speed) and
FLIGHT_DIR/plots/speed_and_obstacle_distance.png (speed over time, with the
planner's obstacle distance under it: the paper's Fig. 6 style).
"""
import json
import os
import sys

from eva_plot_common import map_points, np, plots_dir, plt, read_csv, save


def main():
    directory = sys.argv[1]
    flight = read_csv(os.path.join(directory, "flight.csv"))
    summary = json.load(open(os.path.join(directory, "summary.json")))
    map_path = sys.argv[2] if len(sys.argv) > 2 else None
    if map_path is None and "map" in summary:
        candidate = summary["map"]
        map_path = candidate if os.path.isabs(candidate) else os.path.join(os.getcwd(), candidate)
    out = plots_dir(directory)
    speed = np.sqrt(flight["vx"] ** 2 + flight["vy"] ** 2 + flight["vz"] ** 2)
    z = np.median(flight["z"])

    fig, ax = plt.subplots(figsize=(12, 3.6))
    obstacles = map_points(map_path, (z - 0.3, z + 0.3))
    if obstacles is not None:
        ax.scatter(obstacles[0], obstacles[1], s=1, c="0.35", label="obstacles (map)")
    refs = read_csv(os.path.join(directory, "reference.csv"))
    planned = refs["ok"] == 1
    for k, r in enumerate(np.unique(refs["reference"][planned])):
        sel = planned & (refs["reference"] == r)
        ax.plot(refs["x"][sel], refs["y"][sel], color="tab:red", lw=0.6, alpha=0.6,
                label="references (planned)" if k == 0 else None)
    sc = ax.scatter(flight["x"], flight["y"], c=speed, s=4, cmap="viridis", label="flown")
    fig.colorbar(sc, ax=ax, label="speed (m/s)", shrink=0.8)
    ax.set_aspect("equal")
    ax.legend(loc="upper left", fontsize=7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: %s in %.2f s, mean %.2f m/s" % (
        os.path.basename(os.path.normpath(directory)), summary["outcome"],
        summary["flight_time_s"], summary["mean_speed_mps"]))
    save(fig, os.path.join(out, "top_view_speed.png"))

    plans = read_csv(os.path.join(directory, "plans.csv"))
    first = plans["knot"] == 0
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    a1.plot(flight["t"], speed, label="flown")
    a1.set_ylabel("speed (m/s)")
    a1.legend()
    a2.plot(plans["t"][first], plans["distance"][first], color="tab:red")
    a2.set_ylabel("obstacle distance (m)")
    a2.set_xlabel("t (s)")
    save(fig, os.path.join(out, "speed_and_obstacle_distance.png"))


if __name__ == "__main__":
    main()
