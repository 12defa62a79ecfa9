"""Simulates the built-in coin under phase-shifted sinusoids, recovers it,
scores it against the simulator's truth, integrates a height map and plots
normals, error and height.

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
sees = mesoscan.read_image(out / "capture" / "truth" / "sees_screen.png")
m = mesoscan.evaluate(n, truth, (sees // 257).astype(np.uint8))
print(f"{have.mean():.1%} of the pixels have a normal "
      f"({m['coverage_percent']:.1f} % of those that see a screen); "
      f"mean error {m['mean_deg']:.3f} deg, {m['wrong']} wrong")
surface = mesoscan.integrate(n, setup, method="poisson")
surface.write(out / "surface")  # height.npy/.png/.exr, relit.png, mesh.ply/.obj

fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.5))
a.imshow(np.where(have[..., None], 0.5 + 0.5 * n * [1, -1, -1], 0))
a.set_title("normals (camera frame)")
im = b.imshow(error, vmin=0, vmax=1)
b.set_title("error (deg)")
fig.colorbar(im, ax=b)
im = c.imshow(1000 * surface.height, cmap="viridis")
c.set_title("height (um)")
fig.colorbar(im, ax=c)
for ax in (a, b, c):
    ax.axis("off")
fig.savefig(out / "coin_normals.png", dpi=100, bbox_inches="tight")
