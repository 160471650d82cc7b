#!/usr/bin/python3
"""Writes an eva CSV trajectory again with pandas (python3-pandas), in the
dialects users export logs in, for eva's tests:

  semicolon  sep=";", decimal="," (spreadsheets in most European locales)
  semicolon_quoted  the same with every field quoted (quoting=csv.QUOTE_ALL)
  quoted     R's write.csv layout: the header and a row-name column quoted
             (quoting=csv.QUOTE_NONNUMERIC, index=True, index_label="")
  tabs       sep="\\t"
  units      the columns named with units, the values in them: t [ms],
             x [mm], y [mm], z [mm], vx [m/s], ..., qx ... as they are

usage: export_csv.py IN.csv OUT.csv semicolon|semicolon_quoted|quoted|tabs|units
"""
import csv
import sys

import pandas


def main(source, target, dialect):
    frame = pandas.read_csv(source)
    if dialect == "semicolon":
        frame.to_csv(target, sep=";", decimal=",", index=False)
    elif dialect == "semicolon_quoted":
        frame.to_csv(target, sep=";", decimal=",", index=False, quoting=csv.QUOTE_ALL)
    elif dialect == "quoted":
        frame.index = (frame.index + 1).astype(str)  # R names its rows "1", "2", ...
        frame.to_csv(target, quoting=csv.QUOTE_NONNUMERIC, index=True, index_label="")
    elif dialect == "tabs":
        frame.to_csv(target, sep="\t", index=False)
    elif dialect == "units":
        frame["t"] = frame["t"] * 1000.0
        for axis in "xyz":
            frame[axis] = frame[axis] * 1000.0
        units = {"t": "t [ms]", "x": "x [mm]", "y": "y [mm]", "z": "z [mm]"}
        for name in frame.columns:
            if name.startswith("v"):
                units[name] = name + " [m/s]"
            elif name.startswith("a"):
                units[name] = name + " [m/s^2]"
        frame.rename(columns=units).to_csv(target, index=False)
    else:
        sys.exit("dialect must be semicolon, semicolon_quoted, quoted, tabs or units")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
