#!/usr/bin/python3
"""Plots of an eva ablate (or merge) directory.

usage: plot_ablation.py ABLATION_DIR
writes ABLATION_DIR/plots/success_and_collision_rates.png (bars per scenario
and variant), ABLATION_DIR/plots/flight_time_boxes.png (flight times of the
successful runs) and, when the flights were kept (eva ablate --keep-flights),
ABLATION_DIR/plots/speed_<scenario>.png: the speed over time of each variant
on seed 1 with the obstacle distance under it (the paper's Fig. 6 style).
"""
import os
import sys

from eva_plot_common import np, plots_dir, plt, read_csv, save


def main():
    directory = sys.argv[1]
    runs = read_csv(os.path.join(directory, "runs.csv"))
    out = plots_dir(directory)
    scenarios = list(dict.fromkeys(runs["scenario"]))
    variants = list(dict.fromkeys(runs["variant"]))
    width = 0.8 / len(variants)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4))
    for k, v in enumerate(variants):
        success, collision = [], []
        for s in scenarios:
            sel = (runs["scenario"] == s) & (runs["variant"] == v)
            success.append(100 * np.mean(runs["outcome"][sel] == "goal"))
            collision.append(100 * np.mean(runs["outcome"][sel] == "collision"))
        x = np.arange(len(scenarios)) + k * width
        a1.bar(x, success, width, label=v)
        a2.bar(x, collision, width, label=v)
    for ax, title in ((a1, "success rate (%)"), (a2, "collision rate (%)")):
        ax.set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2)
        ax.set_xticklabels(scenarios, rotation=20)
        ax.set_title(title)
        ax.legend()
    save(fig, os.path.join(out, "success_and_collision_rates.png"))
    fig, ax = plt.subplots(figsize=(12, 4))
    data, labels = [], []
    for s in scenarios:
        for v in variants:
            sel = (runs["scenario"] == s) & (runs["variant"] == v) & (runs["outcome"] == "goal")
            data.append(runs["flight_time_s"][sel])
            labels.append("%s\n%s" % (s, v))
    ax.boxplot(data, labels=labels)
    ax.set_ylabel("flight time of successful runs (s)")
    save(fig, os.path.join(out, "flight_time_boxes.png"))
    flights = os.path.join(directory, "flights")
    if not os.path.isdir(flights):
        return
    for s in scenarios:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
        drawn = False
        for v in variants:
            sel = np.nonzero((runs["scenario"] == s) & (runs["variant"] == v) & (runs["seed"] == 1))[0]
            if len(sel) == 0:
                continue
            path = os.path.join(flights, "%06d.csv" % int(runs["run_index"][sel[0]]))
            if not os.path.exists(path):
                continue
            f = read_csv(path)
            label = "%s (%s)" % (v, runs["outcome"][sel[0]])
            a1.plot(f["t"], f["speed_mps"], label=label)
            a2.plot(f["t"], f["clearance_m"], label=label)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        a1.set_ylabel("speed (m/s)")
        a1.legend()
        a1.set_title(s + ", seed 1")
        a2.set_ylabel("obstacle distance (m)")
        a2.set_xlabel("t (s)")
        save(fig, os.path.join(out, "speed_%s.png" % s))


if __name__ == "__main__":
    main()
