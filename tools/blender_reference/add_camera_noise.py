#!/usr/bin/env python3
"""Copies a capture folder as a camera with a finite well would record it:
the white frame's 99th percentile at 80 % of FULL_WELL electrons, every
photo (patterns, black, white) with its shot noise (Poisson) and READ_E
electrons of read noise (Gaussian), back in the capture's 16-bit units.
Renders are noise-free apart from the path tracer's sampling; this shows
what a real sensor's noise does to a decoder. A development tool
(python3-numpy, python3-pil).

usage: add_camera_noise.py CAPTURE OUT FULL_WELL READ_E SEED
  e.g. add_camera_noise.py testdata/reference/two_screen_plastic_wall_dielectric_phase_800x600_centre
       noisy 6000 3 1   (a webcam's small pixels)
"""
import json
import os
import shutil
import sys

import numpy as np
from PIL import Image


def main(capture, out, full_well, read_e, seed):
    manifest = json.load(open(os.path.join(capture, "manifest.json")))
    photos = manifest["images"] + [manifest["black"], manifest["white"]]
    if os.path.exists(out):
        sys.exit(f"{out}: already exists")
    shutil.copytree(capture, out)
    white = np.array(Image.open(os.path.join(capture, manifest["white"])))
    electrons = 0.8 * full_well / np.percentile(white.astype(float), 99)
    rng = np.random.default_rng(seed)
    for photo in photos:
        value = np.array(Image.open(os.path.join(capture, photo))).astype(float)
        e = rng.poisson(value * electrons) + rng.normal(0, read_e, value.shape)
        noisy = np.clip(np.round(e / electrons), 0, 65535).astype(np.uint16)
        Image.fromarray(noisy).save(os.path.join(out, photo))
    print(f"{out}: {electrons:.3f} electrons per value, white median "
          f"{np.median(white) * electrons:.0f} electrons")


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]),
         int(sys.argv[5]))
