#!/usr/bin/env python3
"""Prints the demo's result tables from the files eva wrote in OUT (see demo.sh)."""
import json
import os
import sys


def maps_table(out):
    rows = [json.loads(line) for line in open(os.path.join(out, "maps.jsonl")) if line.strip()]
    head = (f"{'map':<22} {'format':<8} {'read':>8} {'grid':>13} {'res m':>6} {'occupied':>9} "
            f"{'ESDF ms':>8} {'Mvox/s':>7} {'d min m':>8} {'d max m':>8}")
    print(head)
    print("-" * len(head))
    for r in rows:
        grid = "x".join(str(d) for d in r["dims"])
        rate = r["voxels"] / r["esdf_ms"] / 1e3 if r["esdf_ms"] > 0 else float("nan")
        print(f"{os.path.basename(r['path']):<22} {r['format']:<8} {r['points']:>8} {grid:>13} "
              f"{r['resolution']:>6.2f} {r['occupied_voxels']:>9} {r['esdf_ms']:>8.1f} {rate:>7.1f} "
              f"{r['min_distance']:>8.3f} {r['max_distance']:>8.3f}")


def reference_table(out):
    names = ["forest_0.04", "forest_0.16", "forest_0.28", "forest_0.40", "gate", "ring", "gap"]
    head = (f"{'world':<12} {'A*':<8} {'expanded':>8} {'A* ms':>7} {'guide m':>8} {'MPC it':>6} "
            f"{'MPC ms':>7} {'guide clr m':>11} {'ref clr m':>9} {'total ms':>8}")
    print()
    print(head)
    print("-" * len(head))
    for n in names:
        s = json.load(open(os.path.join(out, f"reference_{n}", "summary.json")))
        a = s["astar"]
        if a["status"] != "success":
            print(f"{n:<12} {a['status']:<8} {a['expansions']:>8} {a['time_ms']:>7.1f}")
            continue
        m = s["low_level_mpc"]
        print(f"{n:<12} {'ok':<8} {a['expansions']:>8} {a['time_ms']:>7.1f} {s['guide']['length_m']:>8.2f} "
              f"{m['iterations']:>6} {m['time_ms']:>7.1f} {s['guide']['min_clearance_m']:>11.3f} "
              f"{s['reference']['min_clearance_m']:>9.3f} {s['total_ms']:>8.1f}")


if __name__ == "__main__":
    maps_table(sys.argv[1])
    reference_table(sys.argv[1])
