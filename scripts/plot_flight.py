#!/usr/bin/python3
"""Plots of an eva flight directory (eva fly --plot, or by hand).

usage: plot_flight.py FLIGHT_DIR [MAP.pcd] [--plot-mode auto|xy|xz|yz]
writes FLIGHT_DIR/plots/top_view_speed.png (the map's obstacles near the
flight, the planned references, the flown path coloured by speed, on the
plane the flight spans) and FLIGHT_DIR/plots/speed_and_obstacle_distance.png
(speed over time, with the planner's obstacle distance under it: the paper's
Fig. 6 style).
"""
import argparse
import json
import os

from eva_plot_common import (axis_name, legend_outside, map_points, np, plane_axes,
                             plot_mode_argument, plots_dir, plt, read_csv, save)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("directory")
    parser.add_argument("map", nargs="?")
    plot_mode_argument(parser)
    args = parser.parse_args()
    directory = args.directory
    flight = read_csv(os.path.join(directory, "flight.csv"))
    summary = json.load(open(os.path.join(directory, "summary.json")))
    map_path = args.map
    if map_path is None and "map" in summary:
        candidate = summary["map"]
        map_path = candidate if os.path.isabs(candidate) else os.path.join(os.getcwd(), candidate)
    out = plots_dir(directory)
    speed = np.sqrt(flight["vx"] ** 2 + flight["vy"] ** 2 + flight["vz"] ** 2)
    flown = np.vstack([flight["x"], flight["y"], flight["z"]]).T
    a, b = plane_axes(args.plot_mode, flown)
    third = 3 - a - b
    level = np.median(flown[:, third])
    extent = flown.max(axis=0) - flown.min(axis=0)
    wide = extent[a] > 2.5 * max(extent[b], 1e-9)

    fig, ax = plt.subplots(figsize=(12, 4.2) if wide else (8, 7))
    obstacles = map_points(map_path, (a, b), (level - 0.3, level + 0.3))
    if obstacles is not None:
        ax.scatter(obstacles[0], obstacles[1], s=1, c="0.35", label="obstacles (map)")
    refs = read_csv(os.path.join(directory, "reference.csv"))
    planned = refs["ok"] == 1
    ref_xyz = np.vstack([refs["x"], refs["y"], refs["z"]]).T
    for k, r in enumerate(np.unique(refs["reference"][planned])):
        sel = planned & (refs["reference"] == r)
        ax.plot(ref_xyz[sel, a], ref_xyz[sel, b], color="tab:red", lw=0.6, alpha=0.6,
                label="references (planned)" if k == 0 else None)
    sc = ax.scatter(flown[:, a], flown[:, b], c=speed, s=4, cmap="viridis", label="flown")
    fig.colorbar(sc, ax=ax, label="speed (m/s)", shrink=0.8)
    ax.set_aspect("equal")
    legend_outside(ax)
    ax.set_xlabel(axis_name(a))
    ax.set_ylabel(axis_name(b))
    ax.set_title("%s: %s in %.2f s, mean %.2f m/s" % (
        os.path.basename(os.path.normpath(directory)), summary["outcome"],
        summary["flight_time_s"], summary["mean_speed_mps"]))
    save(fig, os.path.join(out, "top_view_speed.png"))

    plans = read_csv(os.path.join(directory, "plans.csv"))
    first = plans["knot"] == 0
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    a1.plot(flight["t"], speed, label="flown")
    a1.set_ylabel("speed (m/s)")
    a2.plot(plans["t"][first], plans["distance"][first], color="tab:red")
    a2.set_ylabel("obstacle distance (m)")
    a2.set_xlabel("t (s)")
    save(fig, os.path.join(out, "speed_and_obstacle_distance.png"))


if __name__ == "__main__":
    main()
