#!/usr/bin/python3
"""Writes the fidelity scenes (free.pcd, corridor.pcd, pillar.pcd and their
scenario .yaml files) into this folder. The scenes are those on which the
authors' released planner was measured (README.md): a 24 x 8 x 3 m world at
0.1 m, the course from (-10, 0, 1) to (10, 0, 1), full-height cylindrical
pillars of radius 0.3 m:
  free      none (one voxel in a corner, 8 m from the course, since a map
            must hold an obstacle);
  corridor  a pillar every metre at y = -1 and y = 1 for x = -2 .. 4;
  pillar    one at (0, 0.9).
The points are the voxel centres inside the pillars, as eva map gen writes
its worlds. Same script, same bytes.
usage: make_scenes.py [FOLDER]
"""
import os
import sys

LO, HI, RES = (-12.0, -4.0, 0.0), (12.0, 4.0, 3.0), 0.1


def centres(lo, hi):
    n = int(round((hi - lo) / RES))
    return [lo + RES * (i + 0.5) for i in range(n)]


def write(folder, name, pillars):
    xs, ys, zs = centres(LO[0], HI[0]), centres(LO[1], HI[1]), centres(LO[2], HI[2])
    columns = [(x, y) for x in xs for y in ys
               if any((x - cx) ** 2 + (y - cy) ** 2 <= r * r for cx, cy, r in pillars)]
    points = [(x, y, z) for x, y in columns for z in zs] or [(xs[0], ys[0], zs[0])]
    with open(os.path.join(folder, name + ".pcd"), "w") as f:
        f.write("# %s: eva's fidelity scene (datasets/fidelity/make_scenes.py)\n" % name)
        f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
        f.write("WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n"
                % (len(points), len(points)))
        for p in points:
            f.write("%.2f %.2f %.2f\n" % p)
    with open(os.path.join(folder, name + ".yaml"), "w") as f:
        f.write("# The %s fidelity scene (README.md).\n" % name)
        f.write("name: %s\nmap: %s.pcd\n" % (name, name))
        f.write("bounds: {min: [%g, %g, %g], max: [%g, %g, %g]}\n" % (LO + HI))
        f.write("resolution: %g\nstart: [-10, 0, 1]\ngoal: [10, 0, 1]\n" % RES)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    write(folder, "free", [])
    write(folder, "corridor", [(x, y, 0.3) for x in range(-2, 5) for y in (-1.0, 1.0)])
    write(folder, "pillar", [(0.0, 0.9, 0.3)])


if __name__ == "__main__":
    main()
