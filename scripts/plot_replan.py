#!/usr/bin/python3
"""Plots of an eva replan directory.

usage: plot_replan.py REPLAN_DIR [MAP.pcd] [--plot-mode auto|xy|xz|yz]
writes, under REPLAN_DIR/plots/:
  route_top_view.png          one top view (the plane the log spans): the
                              logged path, every open-loop plan and the
                              re-flight;
  open_loop_error_over_time.png  each plan's distance to the log over its
                              horizon (RMS and max) and the planned and
                              logged speeds, per instant;
and the re-flight's own plots under REPLAN_DIR/refly/plots/. The logged path
is REPLAN_DIR/log.csv, the log as eva read it.
"""
import argparse
import json
import os
import subprocess
import sys

from eva_plot_common import (axis_name, legend_outside, map_points, np, plane_axes,
                             plot_mode_argument, plots_dir, plt, read_csv, save)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("directory")
    parser.add_argument("map", nargs="?")
    plot_mode_argument(parser)
    args = parser.parse_args()
    directory = args.directory
    out = plots_dir(directory)
    o = read_csv(os.path.join(directory, "open_loop.csv"))
    plans = read_csv(os.path.join(directory, "open_loop_plans.csv"))
    log = read_csv(os.path.join(directory, "log.csv"))
    logged = np.vstack([log["x"], log["y"], log["z"]]).T
    refly_csv = os.path.join(directory, "refly", "flight.csv")
    refly = None
    if os.path.exists(refly_csv):
        r = read_csv(refly_csv)
        refly = np.vstack([r["x"], r["y"], r["z"]]).T
    plan_xyz = np.vstack([plans["x"], plans["y"], plans["z"]]).T
    views = [v for v in (logged, refly, plan_xyz) if v is not None and len(v)]
    a, b = plane_axes(args.plot_mode, *views)
    summary = json.load(open(os.path.join(directory, "replan.json")))

    fig, ax = plt.subplots(figsize=(8, 7))
    if views:
        level = np.median(views[0][:, 3 - a - b])
        obstacles = map_points(args.map, (a, b), (level - 0.3, level + 0.3))
        if obstacles is not None:
            ax.scatter(obstacles[0], obstacles[1], s=1, c="0.7", label="obstacles (map)")
    ax.plot(logged[:, a], logged[:, b], color="k", lw=1.0, label="logged")
    for k, i in enumerate(np.unique(plans["instant"])):
        sel = plans["instant"] == i
        ax.plot(plan_xyz[sel, a], plan_xyz[sel, b], color="tab:blue", lw=0.6, alpha=0.5,
                label="open-loop plans (2 s)" if k == 0 else None)
    if refly is not None:
        ax.plot(refly[:, a], refly[:, b], color="tab:red", lw=1.0, label="re-flight")
    ax.set_aspect("equal")
    ax.set_xlabel(axis_name(a))
    ax.set_ylabel(axis_name(b))
    title = "route: %s" % summary.get("route", "")
    closed = summary.get("closed_loop")
    if closed:
        title += "; re-flight %s, %.1f m (logged %.1f), coverage %.2f m" % (
            closed["outcome"], closed["path_length_m"]["replanned"],
            closed["path_length_m"]["logged"], closed["route_coverage_m"])
    ax.set_title(title, fontsize=9)
    legend_outside(ax)
    save(fig, os.path.join(out, "route_top_view.png"))

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    t = o["t"] - o["t"][0]
    a1.plot(t, o["position_rms_m"], label="RMS")
    a1.plot(t, o["position_max_m"], label="max")
    a1.set_ylabel("plan to log (m)")
    legend_outside(a1)
    a2.plot(t, o["planned_speed_mps"], label="planned")
    a2.plot(t, o["logged_speed_mps"], label="logged")
    a2.set_ylabel("mean speed over the horizon (m/s)")
    a2.set_xlabel("t from the log's start (s)")
    legend_outside(a2)
    save(fig, os.path.join(out, "open_loop_error_over_time.png"))
    if refly is not None:
        here = os.path.dirname(os.path.abspath(__file__))
        extra = [args.map] if args.map else []
        subprocess.check_call([sys.executable, os.path.join(here, "plot_flight.py"),
                               os.path.join(directory, "refly")] + extra +
                              ["--plot-mode", args.plot_mode])


if __name__ == "__main__":
    main()
