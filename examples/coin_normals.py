"""Simulates the built-in coin under phase-shifted sinusoids, recovers it and
plots the normals and their error against the simulator's truth.

    PYTHONPATH=build/python python3 examples/coin_normals.py OUT_DIR
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt
import numpy as np

import mesoscan

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "coin_example")
setup = mesoscan.two_screen_setup(camera_width=160, camera_height=120)
model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
mesoscan.simulate(out / "capture", setup, model, sample="coin")
r = mesoscan.recover(out / "capture")

n = r.normals
truth = np.load(out / "capture" / "truth" / "normals.npy")
have = np.isfinite(n).all(axis=2) & np.isfinite(truth).all(axis=2)
error = np.full(n.shape[:2], np.nan, np.float32)
error[have] = np.degrees(np.arccos(np.clip((n[have] * truth[have]).sum(1), -1, 1)))
print(f"{have.mean():.1%} of the pixels have a normal; "
      f"mean error {np.nanmean(error):.3f} deg")

fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
a.imshow(np.where(have[..., None], 0.5 + 0.5 * n * [1, -1, -1], 0))
a.set_title("normals (camera frame)")
im = b.imshow(error, vmin=0, vmax=1)
b.set_title("error (deg)")
fig.colorbar(im, ax=b)
for ax in (a, b):
    ax.axis("off")
fig.savefig(out / "coin_normals.png", dpi=100, bbox_inches="tight")
