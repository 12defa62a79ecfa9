#!/usr/bin/env python3
"""Per-pixel comparison of two capture folders of the same model and setup
(mesoscan's renderer against a Cycles reference): every pattern photo as a
share of its own pixel's white - black level, so that exposure and units
drop out; prints, per photo, the median and 95th percentile of the absolute
difference, and over all photos the RMS difference and the two captures'
medians. A development tool (python3-numpy, python3-opencv).

usage: compare_captures.py A B
"""
import json
import sys

import cv2
import numpy as np


def load(folder):
    manifest = json.load(open(f"{folder}/manifest.json"))

    def read(name):
        return cv2.imread(f"{folder}/{name}", cv2.IMREAD_UNCHANGED).astype(
            np.float64)

    black = read(manifest["black"])
    level = read(manifest["white"]) - black
    return manifest["images"], [(read(n) - black) for n in manifest["images"]], level


def main(a, b):
    names, photos_a, level_a = load(a)
    names_b, photos_b, level_b = load(b)
    if len(names) != len(names_b):
        sys.exit(f"{a} has {len(names)} photos, {b} {len(names_b)}")
    lit = (level_a > 0) & (level_b > 0)
    diffs = []
    for name, pa, pb in zip(names, photos_a, photos_b):
        d = np.abs(pa[lit] / level_a[lit] - pb[lit] / level_b[lit])
        diffs.append(d)
        print(f"{name}: median |difference| {np.median(d):.4f}, p95 "
              f"{np.percentile(d, 95):.4f} of the white level")
    all_d = np.concatenate(diffs)
    print(f"all {len(names)} photos: RMS difference {np.sqrt(np.mean(all_d ** 2)):.4f}, "
          f"median {np.median(all_d):.4f} of the white level over "
          f"{lit.sum()} pixels")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])
