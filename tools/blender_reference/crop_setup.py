#!/usr/bin/env python3
"""Writes a setup whose camera is a window of a finer camera: the same
rig with K scaled by FACTOR (pixel centres at integers, as in OpenCV) and
cut to WIDTH x HEIGHT, about the principal point or with its top-left
pixel at (X0, Y0) of the finer camera. Renders of the window show the
sample at the finer camera's pixel density for a fraction of its pixels.
A development tool (no dependencies beyond Python).

usage: crop_setup.py SETUP FACTOR WIDTH HEIGHT OUT [X0 Y0]
  e.g. crop_setup.py setup.json 5 200 150 crop.json   (the central 200 x 150
       of an 800 x 600 camera, from a 160 x 120 rig)
       crop_setup.py setup.json 5 200 150 crop.json 0 0   (its top-left
       corner)
"""
import json
import sys


def main(path, factor, width, height, out, origin=None):
    setup = json.load(open(path))
    cam = setup["camera"]
    k = cam["K"]
    fine_w, fine_h = cam["width"] * factor, cam["height"] * factor
    if origin is None:
        x0, y0 = (fine_w - width) // 2, (fine_h - height) // 2
    else:
        x0, y0 = origin
    if not (0 <= x0 and x0 + width <= fine_w and 0 <= y0 and
            y0 + height <= fine_h):
        sys.exit(f"{path}: a {width} x {height} window at ({x0}, {y0}) "
                 f"leaves the {fine_w} x {fine_h} camera")
    k[0][0] *= factor
    k[1][1] *= factor
    k[0][2] = (k[0][2] + 0.5) * factor - 0.5 - x0
    k[1][2] = (k[1][2] + 0.5) * factor - 0.5 - y0
    cam["width"], cam["height"] = width, height
    with open(out, "w") as f:
        json.dump(setup, f, indent=1)


if __name__ == "__main__":
    if len(sys.argv) not in (6, 8):
        sys.exit(__doc__)
    origin = (int(sys.argv[6]), int(sys.argv[7])) if len(sys.argv) == 8 else None
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]),
         sys.argv[5], origin)
