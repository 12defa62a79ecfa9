#!/usr/bin/env python3
"""Writes a setup whose camera is a window of a finer camera: the same
rig with K scaled by FACTOR (pixel centres at integers, as in OpenCV) and
cut to WIDTH x HEIGHT about the principal point. Renders of the window
show the sample at the finer camera's pixel density for a fraction of its
pixels. A development tool (no dependencies beyond Python).

usage: crop_setup.py SETUP FACTOR WIDTH HEIGHT OUT
  e.g. crop_setup.py setup.json 5 200 150 crop.json   (the central 200 x 150
       of an 800 x 600 camera, from a 160 x 120 rig)
"""
import json
import sys


def main(path, factor, width, height, out):
    setup = json.load(open(path))
    cam = setup["camera"]
    k = cam["K"]
    x0 = (cam["width"] * factor - width) // 2
    y0 = (cam["height"] * factor - height) // 2
    k[0][0] *= factor
    k[1][1] *= factor
    k[0][2] = (k[0][2] + 0.5) * factor - 0.5 - x0
    k[1][2] = (k[1][2] + 0.5) * factor - 0.5 - y0
    cam["width"], cam["height"] = width, height
    with open(out, "w") as f:
        json.dump(setup, f, indent=1)


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]),
         sys.argv[5])
