#!/usr/bin/python3
"""Plots of an eva compare directory.

usage: plot_compare.py COMPARE_DIR
writes COMPARE_DIR/plots/position_error_over_time.png and
COMPARE_DIR/plots/top_view_ref_and_estimate.png.
"""
import os
import sys

from eva_plot_common import plots_dir, plt, read_csv, save


def main():
    directory = sys.argv[1]
    e = read_csv(os.path.join(directory, "errors.csv"))
    out = plots_dir(directory)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(e["t_from_start"], e["error_m"])
    ax.set_xlabel("t from the first pair (s)")
    ax.set_ylabel("position error (m)")
    save(fig, os.path.join(out, "position_error_over_time.png"))
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(e["ref_x"], e["ref_y"], label="reference")
    ax.plot(e["x"], e["y"], "--", label="estimate (aligned)")
    ax.set_aspect("equal")
    ax.legend()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    save(fig, os.path.join(out, "top_view_ref_and_estimate.png"))


if __name__ == "__main__":
    main()
