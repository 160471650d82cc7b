"""Shared helpers of eva's plotting scripts (matplotlib, numpy; Debian's python3-*)."""
import csv
import os
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    """Columns of a CSV file with a header, as numpy arrays (strings kept where not numeric)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    columns = {}
    for key in rows[0].keys() if rows else []:
        values = [r[key] for r in rows]
        try:
            columns[key] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            columns[key] = np.array(values)
    return columns


def read_pcd_xyz(path):
    """x, y, z of a PCD file (ascii or binary; float32/float64 fields)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if not line or line.startswith("#"):
                continue
            key, _, value = line.partition(" ")
            header[key] = value.split()
            if key == "DATA":
                break
        fields, sizes, types = header["FIELDS"], [int(s) for s in header["SIZE"]], header["TYPE"]
        counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
        points = int(header["POINTS"][0])
        if header["DATA"][0] == "ascii":
            data = np.loadtxt(f, ndmin=2)
            index = {name: sum(counts[:i]) for i, name in enumerate(fields)}
            return data[:, index["x"]], data[:, index["y"]], data[:, index["z"]]
        if header["DATA"][0] != "binary":
            return None
        fmt = "".join(
            {("F", 4): "f", ("F", 8): "d", ("U", 1): "B", ("U", 2): "H", ("U", 4): "I",
             ("I", 1): "b", ("I", 2): "h", ("I", 4): "i"}[(t, s)] * c
            for t, s, c in zip(types, sizes, counts))
        record = struct.calcsize("<" + fmt)
        raw = np.frombuffer(f.read(record * points), dtype=np.uint8)
        offsets, offset = {}, 0
        for name, s, c in zip(fields, sizes, counts):
            offsets[name] = (offset, s)
            offset += s * c
        def column(name):
            start, size = offsets[name]
            dtype = np.float32 if size == 4 else np.float64
            view = raw.reshape(points, record)[:, start:start + size].copy()
            return view.view(dtype).ravel()
        return column("x"), column("y"), column("z")


AXES = {"x": 0, "y": 1, "z": 2}


def plane_axes(mode, *xyz_arrays):
    """The two axes (indices into x, y, z) of a top view: those of --plot-mode
    (xy, xz, yz), or with "auto" the two along which the data (N x 3 arrays)
    extends most, in x, y, z order."""
    if mode and mode != "auto":
        return AXES[mode[0]], AXES[mode[1]]
    data = np.vstack([a for a in xyz_arrays if len(a)])
    extent = data.max(axis=0) - data.min(axis=0)
    return tuple(sorted(np.argsort(-extent)[:2]))


def axis_name(index):
    return "xyz"[index] + " (m)"


def map_points(map_path, axes=(0, 1), band=None):
    """Obstacle points of a map file for a view on `axes`, within `band` (lo,
    hi) of the third axis (PCD only; None otherwise)."""
    if not map_path or not map_path.endswith(".pcd") or not os.path.exists(map_path):
        return None
    xyz = read_pcd_xyz(map_path)
    if xyz is None:
        return None
    xyz = np.vstack(xyz).T
    if band is not None:
        third = 3 - axes[0] - axes[1]
        xyz = xyz[(xyz[:, third] >= band[0]) & (xyz[:, third] <= band[1])]
    return xyz[:, axes[0]], xyz[:, axes[1]]


def legend_outside(ax, fig=None):
    """The legend below the axes, off the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.14),
                  ncol=min(4, len(handles)), fontsize=7, frameon=False)


def plot_mode_argument(parser):
    parser.add_argument("--plot-mode", default="auto", choices=["auto", "xy", "xz", "yz"],
                        help="plane of the top views (auto: the two axes of largest extent)")


def plots_dir(result_dir):
    d = os.path.join(result_dir, "plots")
    os.makedirs(d, exist_ok=True)
    return d


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print("wrote " + path, file=sys.stderr)
