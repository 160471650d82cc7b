#!/usr/bin/python3
"""Plots of an eva replan directory.

usage: plot_replan.py REPLAN_DIR [MAP.pcd]
writes REPLAN_DIR/plots/open_loop_error_over_time.png (planned vs logged
over each horizon) and, after a closed-loop re-flight, the re-flight's plots
under REPLAN_DIR/refly/plots/.
"""
import os
import subprocess
import sys

from eva_plot_common import plots_dir, plt, read_csv, save


def main():
    directory = sys.argv[1]
    o = read_csv(os.path.join(directory, "open_loop.csv"))
    out = plots_dir(directory)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    t = o["t"] - o["t"][0]
    a1.plot(t, o["position_rms_m"], label="RMS")
    a1.plot(t, o["position_max_m"], label="max")
    a1.set_ylabel("planned vs logged (m)")
    a1.legend()
    a2.plot(t, o["planned_speed_mps"], label="planned")
    a2.plot(t, o["logged_speed_mps"], label="logged")
    a2.set_ylabel("mean speed over the horizon (m/s)")
    a2.set_xlabel("t from the log's start (s)")
    a2.legend()
    save(fig, os.path.join(out, "open_loop_error_over_time.png"))
    refly = os.path.join(directory, "refly")
    if os.path.exists(os.path.join(refly, "flight.csv")):
        here = os.path.dirname(os.path.abspath(__file__))
        subprocess.check_call([sys.executable, os.path.join(here, "plot_flight.py"), refly] + sys.argv[2:3])


if __name__ == "__main__":
    main()
