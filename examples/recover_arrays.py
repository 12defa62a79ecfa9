"""Recovers photos held in numpy arrays, as from one's own camera code: here
the photos of a simulated capture are read into arrays first.

    PYTHONPATH=build/python python3 examples/recover_arrays.py OUT_DIR
"""
import pathlib
import sys

import numpy as np

import mesoscan

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "arrays_example")
setup = mesoscan.two_screen_setup(camera_width=96, camera_height=72)
model = mesoscan.create_model("CODEDILLUMINATION_GRAY_COMPLEMENTS", 16, 16)
mesoscan.simulate(out / "capture", setup, model, sample="bumps",
                  perfect_mirror=True)

photos = [mesoscan.read_image(out / "capture" / f"pattern_{j:04d}.png")
          for j in range(model.num_patterns)]  # H x W uint16 each
black = mesoscan.read_image(out / "capture" / "black.png")
white = mesoscan.read_image(out / "capture" / "white.png")

r = mesoscan.recover_images(setup, model, photos, black, white)
have = np.isfinite(r.normals).all(axis=2)
print(f"{r.method}: {have.sum()} of {have.size} pixels have a normal")
r.write(out / "result")  # the files `mesoscan recover` writes
