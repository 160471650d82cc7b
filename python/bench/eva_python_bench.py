#!/usr/bin/env python3
"""Benchmarks of the Python module (not tests; run by hand):

    PYTHONPATH=build/python /usr/bin/python3 python/bench/eva_python_bench.py

1. Map.query on 10^6 points of the paper's 0.16 forest, along a path and
   scattered, tricubic with the Hessian and trilinear; the per-point cost
   against the C++ benchmark's (build/tests/bench/esdf_bench BM_Query),
   measured in the same run.
2. Two seeds flown by two threads against one thread flying both: the GIL
   is released while flying.
"""
import json
import os
import subprocess
import tempfile
import threading
import time

import numpy as np

import eva

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
N = 1_000_000


def best_of(runs, f):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    world, scenario = eva.generate_world("forest", seed=1, density=0.16)
    rng = np.random.default_rng(1)
    lo = world.spec["origin"]
    hi = lo + world.spec["resolution"] * np.array(world.spec["dims"])
    scattered = rng.uniform(lo, hi, (N, 3))
    s = np.linspace(0.0, 1.0, N)
    path = np.column_stack([lo[0] + 0.5 + (hi[0] - lo[0] - 1.0) * s, 0.5 * np.sin(40 * s),
                            1.0 + 0.3 * np.cos(25 * s)])
    cxx = {}
    bench = os.path.join(ROOT, "build", "tests", "bench", "esdf_bench")
    if os.path.exists(bench):
        with tempfile.NamedTemporaryFile(suffix=".json") as out:
            subprocess.run([bench, "--benchmark_filter=BM_Query", "--benchmark_out=" + out.name,
                            "--benchmark_out_format=json"], capture_output=True, check=True)
            results = json.load(open(out.name))
        for b in results["benchmarks"]:
            cxx[b["name"].split("/")[1]] = b["cpu_time"]  # ns per query
    print(f"Map.query on {N} points (best of 3), against esdf_bench in the same run")
    print(f"{'query':40} {'s':>7} {'ns/point':>9} {'C++ ns':>7} {'ratio':>6}")
    for name, points, interp, hessian, key in (
            ("tricubic + Hessian, along a path", path, "tricubic", True,
             "tricubic_with_hessian_along_path"),
            ("tricubic + Hessian, scattered", scattered, "tricubic", True,
             "tricubic_with_hessian_scattered"),
            ("tricubic, along a path", path, "tricubic", False, None),
            ("trilinear, along a path", path, "trilinear", False, "trilinear_along_path"),
            ("trilinear, scattered", scattered, "trilinear", False, "trilinear_scattered")):
        t = best_of(3, lambda: world.query(points, hessian=hessian, interp=interp))
        ns = t / N * 1e9
        ref = cxx.get(key)
        print(f"{name:40} {t:7.3f} {ns:9.1f} {ref if ref else float('nan'):7.1f} "
              f"{ns / ref if ref else float('nan'):6.2f}")


    def fly(seed):
        eva.fly(world, start=scenario["start"], goal=scenario["goal"],
                vehicle={"kind": "quadrotor", "seed": seed}, sensing={"mode": "range"})

    one = best_of(1, lambda: (fly(1), fly(2)))
    threads = [threading.Thread(target=fly, args=(seed,)) for seed in (1, 2)]

    def both():
        for th in threads:
            th.start()
        for th in threads:
            th.join()

    two = best_of(1, both)
    print(f"\ntwo flights (quadrotor, range sensing): one thread {one:.2f} s, two threads "
          f"{two:.2f} s: {one / two:.2f}x (cores: {os.cpu_count()})")


if __name__ == "__main__":
    main()
