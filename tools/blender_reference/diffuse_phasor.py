#!/usr/bin/env python3
"""Analysis of the diffuse light in a phase capture of a flat sample: how
far the screen-wide period's decoded position is off, as recorded and after
subtracting the diffuse reflection that the lit screens predict. A
development tool for the dielectric decoding (python3-numpy, python3-opencv);
not run by the tests; a few seconds at 160 x 120.

Per pixel, the diffuse light from screen cell s is G_s = cos(at the sample)
cos(at the screen) / (pi d^2) dA (the sample taken as its base plane); the
diffuse share of the white level is 1 minus the specular share, taken as
the 256-pixel period's contrast; the diffuse part of the coarse period's
N-step phasor is that share times the white level times
sum_s G_s e_k(s) e^(i delta_k) / sum_s G_s, from the patterns as shown
(gamma 2.2). Subtracting it leaves the highlight's phasor.

usage: diffuse_phasor.py CAPTURE PATTERNS
  CAPTURE   a render_capture.py folder of a flat sample under a
            PHASESHIFT 4096, 256, 32 x 4 model on one screen
  PATTERNS  the `mesoscan patterns` folder it was rendered from
"""
import json
import sys

import cv2
import numpy as np

CELLS = (128, 72)  # screen cells across and down
STEPS = 4


def main(capture, patterns):
    setup = json.load(open(f"{capture}/setup.json"))
    cam = setup["camera"]
    k = np.array(cam["K"])
    w, h = cam["width"], cam["height"]
    p0 = np.array(setup["sample"]["point"])
    n0 = np.array(setup["sample"]["normal"])
    screen = setup["screens"][0]
    t = np.array(screen["camera_from_screen"])
    rot, origin = t[:3, :3], t[:3, 3]
    pitch = screen["pixel_pitch_mm"][0]
    sw, sh = screen["width_px"], screen["height_px"]
    ys, xs = np.mgrid[0:h, 0:w]
    rays = np.stack([(xs - k[0, 2]) / k[0, 0], (ys - k[1, 2]) / k[1, 1],
                     np.ones((h, w))], -1)
    rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
    points = rays * ((p0 @ n0) / (rays @ n0))[..., None]
    cx, cy = CELLS
    u, v = np.meshgrid((np.arange(cx) + 0.5) * sw / cx,
                       (np.arange(cy) + 0.5) * sh / cy)
    cells = np.stack([u * pitch, v * pitch, np.zeros_like(u)], -1) @ rot.T
    cells = (cells + origin).reshape(-1, 3)
    emit = -rot[:, 2]
    area = (sw / cx * pitch) * (sh / cy * pitch)
    flat = points.reshape(-1, 3)
    g = np.zeros((flat.shape[0], cells.shape[0]), np.float32)
    for i in range(0, flat.shape[0], 2000):
        d = cells[None] - flat[i:i + 2000, None]
        r = np.linalg.norm(d, axis=-1)
        g[i:i + 2000] = (np.clip((d @ n0) / r, 0, None) *
                         np.clip(-(d @ emit) / r, 0, None) /
                         (np.pi * r * r) * area)

    def emission(path):
        linear = (cv2.imread(path, cv2.IMREAD_GRAYSCALE) / 255.0) ** 2.2
        return cv2.resize(linear, CELLS, interpolation=cv2.INTER_AREA).ravel()

    def phasor(stack):
        return sum(stack[j] * np.exp(2j * np.pi * j / STEPS)
                   for j in range(STEPS))

    names = json.load(open(f"{capture}/manifest.json"))["images"]
    photos = [cv2.imread(f"{capture}/{n}", -1).astype(float).ravel()
              for n in names]
    level = (cv2.imread(f"{capture}/white.png", -1).astype(float) -
             cv2.imread(f"{capture}/black.png", -1).astype(float)).ravel()
    diffuse_white = g.sum(1)
    # Where each pixel's mirror ray meets the screen (the truth).
    refl = rays - 2 * (rays @ n0)[..., None] * n0
    lp, ld = (points - origin) @ rot, refl @ rot
    hit = lp - (lp[..., 2] / ld[..., 2])[..., None] * ld
    truth = [hit[..., 0].ravel() / pitch, hit[..., 1].ravel() / pitch]
    period = 4096.0
    for axis, first in ((0, 0), (1, 3 * STEPS)):
        coarse = phasor(photos[first:first + STEPS])
        shown = [g @ emission(f"{patterns}/pattern_{first + j:03d}_"
                              f"{screen['name']}.png") for j in range(STEPS)]
        predicted = phasor(shown)
        next_period = phasor(photos[first + STEPS:first + 2 * STEPS])
        # A highlight's white is twice its amplitude, 2 |z| / N.
        specular_white = 4 * np.abs(next_period) / STEPS
        share = np.clip(level - specular_white, 0, None) / diffuse_white
        corrected = coarse - share * predicted
        for name, z in (("as recorded", coarse),
                        ("diffuse subtracted", corrected)):
            position = (np.angle(z) % (2 * np.pi)) / (2 * np.pi) * period
            err = (position - truth[axis] + period / 2) % period - period / 2
            print(f"axis {'xy'[axis]}, {name}: median |error| "
                  f"{np.median(np.abs(err)):.1f} px, within 38 px (the "
                  f"256-px period's unwrap tolerance) "
                  f"{100 * np.mean(np.abs(err) < 38):.1f} %")
        print(f"axis {'xy'[axis]}: diffuse share of white, median "
              f"{np.median(share * diffuse_white / level):.3f}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])
