#!/usr/bin/python3
"""Plots of an eva compare directory.

usage: plot_compare.py COMPARE_DIR [--plot-mode auto|xy|xz|yz]
writes COMPARE_DIR/plots/position_error_over_time.png and
COMPARE_DIR/plots/top_view_ref_and_estimate.png (on the plane the
trajectories span: KITTI's ground plane is x-z).
"""
import argparse
import os

from eva_plot_common import (axis_name, legend_outside, np, plane_axes, plot_mode_argument,
                             plots_dir, plt, read_csv, save)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("directory")
    plot_mode_argument(parser)
    args = parser.parse_args()
    e = read_csv(os.path.join(args.directory, "errors.csv"))
    out = plots_dir(args.directory)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(e["t_from_start"], e["error_m"])
    ax.set_xlabel("t from the first pair (s)")
    ax.set_ylabel("position error (m)")
    save(fig, os.path.join(out, "position_error_over_time.png"))
    ref = np.vstack([e["ref_x"], e["ref_y"], e["ref_z"]]).T
    est = np.vstack([e["x"], e["y"], e["z"]]).T
    a, b = plane_axes(args.plot_mode, ref, est)
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(ref[:, a], ref[:, b], label="reference")
    ax.plot(est[:, a], est[:, b], "--", label="estimate (aligned)")
    ax.set_aspect("equal")
    legend_outside(ax)
    ax.set_xlabel(axis_name(a))
    ax.set_ylabel(axis_name(b))
    save(fig, os.path.join(out, "top_view_ref_and_estimate.png"))


if __name__ == "__main__":
    main()
