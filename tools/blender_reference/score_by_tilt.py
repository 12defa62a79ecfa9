#!/usr/bin/env python3
"""Scores a recovery of a reference capture against its ray-cast truth,
counting only the pixels whose mirror ray meets a screen, overall and by
how far the true normal tilts off the base plane. A development tool
(python3-numpy); not run by the tests.

A pixel's mirror ray is its view ray reflected at the truth's normal, from
the ray's point on the setup's base plane (the relief's height is left
out: well under a screen pixel at these distances); it meets a screen when
it crosses the screen's rectangle in front of it.

usage: score_by_tilt.py CAPTURE RESULT
  CAPTURE  a render_capture.py folder with truth/normals.npy
  RESULT   the `mesoscan recover` folder of that capture
"""
import json
import sys

import numpy as np

BANDS = [(0, 2), (2, 5), (5, 10), (10, 20), (20, 90)]  # degrees


def mirror_ray_meets_a_screen(setup, normals):
    cam = setup["camera"]
    k = np.array(cam["K"])
    w, h = cam["width"], cam["height"]
    xs, ys = np.meshgrid(np.arange(w), np.arange(h))
    d = np.stack([(xs - k[0, 2]) / k[0, 0], (ys - k[1, 2]) / k[1, 1],
                  np.ones((h, w))], -1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    r = d - 2 * np.sum(d * normals, -1, keepdims=True) * normals
    p0 = np.array(setup["sample"]["point"])
    n0 = np.array(setup["sample"]["normal"])
    x = d * ((p0 @ n0) / (d @ n0))[..., None]
    meets = np.zeros((h, w), bool)
    for screen in setup["screens"]:
        t = np.array(screen["camera_from_screen"])
        rot, origin = t[:3, :3], t[:3, 3]
        with np.errstate(divide="ignore", invalid="ignore"):
            along = ((origin - x) @ rot[:, 2]) / (r @ rot[:, 2])
        q = (x + r * along[..., None] - origin) @ rot
        u = q[..., 0] / screen["pixel_pitch_mm"][0]
        v = q[..., 1] / screen["pixel_pitch_mm"][1]
        meets |= ((along > 0) & (u >= 0) & (u < screen["width_px"]) &
                  (v >= 0) & (v < screen["height_px"]))
    return meets


def main(capture, result):
    setup = json.load(open(f"{capture}/setup.json"))
    truth = np.load(f"{capture}/truth/normals.npy").astype(float)
    rec = np.load(f"{result}/normals.npy").astype(float)
    has_truth = np.isfinite(truth[..., 0])
    truth[~has_truth] = setup["sample"]["normal"]
    sees = has_truth & mirror_ray_meets_a_screen(setup, truth)
    got = np.isfinite(rec[..., 0]) & sees
    err = np.degrees(np.arccos(np.clip(np.sum(
        np.nan_to_num(rec) * truth, -1), -1, 1)))
    tilt = np.degrees(np.arccos(np.clip(
        truth @ np.array(setup["sample"]["normal"]), -1, 1)))

    def line(name, sel):
        n, g = sel.sum(), (got & sel).sum()
        mean = err[got & sel].mean() if g else float("nan")
        print(f"{name}: {n} pixels meet a screen, {g} with a normal "
              f"({100 * g / max(n, 1):.1f} %), mean {mean:.3f} deg, "
              f"{((err > 5) & got & sel).sum()} more than 5 deg off")

    line("all", sees)
    for lo, hi in BANDS:
        line(f"tilt {lo}-{hi} deg", sees & (tilt >= lo) & (tilt < hi))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
