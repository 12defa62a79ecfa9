#!/usr/bin/env python3
"""Checks the reference renderer's conventions against mesoscan's geometry
on a flat mirror: the screen position `mesoscan recover` decoded at each
pixel (screen_points.npy) against where that pixel's mirror ray, reflected
at the setup's sample plane, meets a screen (computed here from setup.json
alone). Prints the median, 95th percentile and maximum distance in screen
pixels, and exits 1 when the median is above 0.05 pixel.

usage: check_flat_mirror.py CAPTURE RESULT
  CAPTURE  a render_capture.py folder of a flat mirror (its setup.json)
  RESULT   `mesoscan recover --captures CAPTURE --out RESULT`
"""
import json
import sys

import numpy as np


def screen_hits(setup):
    """Per pixel: (screen index, x px, y px) of the reflected ray, or -1."""
    cam = setup["camera"]
    k = np.array(cam["K"])
    w, h = cam["width"], cam["height"]
    p0 = np.array(setup["sample"]["point"], float)
    n = np.array(setup["sample"]["normal"], float)
    ys, xs = np.mgrid[0:h, 0:w]
    rays = np.stack([(xs - k[0, 2]) / k[0, 0], (ys - k[1, 2]) / k[1, 1],
                     np.ones_like(xs, float)], -1)
    rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
    t = (p0 @ n) / (rays @ n)
    points = rays * t[..., None]
    refl = rays - 2 * (rays @ n)[..., None] * n
    out = np.full((h, w, 3), -1.0)
    for i, s in enumerate(setup["screens"]):
        m = np.array(s["camera_from_screen"])
        r, o = m[:3, :3], m[:3, 3]
        local_p = (points - o) @ r  # r^T (p - o)
        local_d = refl @ r
        tt = -local_p[..., 2] / local_d[..., 2]
        hit = local_p + tt[..., None] * local_d
        sx = hit[..., 0] / s["pixel_pitch_mm"][0]
        sy = hit[..., 1] / s["pixel_pitch_mm"][1]
        ok = (tt > 0) & (sx >= 0) & (sx < s["width_px"]) & (sy >= 0) & \
             (sy < s["height_px"]) & (out[..., 0] < 0)
        out[ok] = np.stack([np.full(ok.sum(), i), sx[ok], sy[ok]], -1)
    return out


def decoded_pixels(setup, points, index):
    """Decoded screen points (camera frame, mm) as screen pixels."""
    out = np.full(points.shape[:2] + (2,), np.nan)
    for i, s in enumerate(setup["screens"]):
        m = np.array(s["camera_from_screen"])
        local = (points - m[:3, 3]) @ m[:3, :3]
        on = index == i + 1
        out[on, 0] = local[on, 0] / s["pixel_pitch_mm"][0]
        out[on, 1] = local[on, 1] / s["pixel_pitch_mm"][1]
    return out


def main(capture, result):
    setup = json.load(open(f"{capture}/setup.json"))
    truth = screen_hits(setup)
    points = np.load(f"{result}/screen_points.npy")
    import cv2  # the index image; OpenCV only here

    index = cv2.imread(f"{result}/screen_index.png", cv2.IMREAD_UNCHANGED)
    decoded = decoded_pixels(setup, points, index)
    both = (truth[..., 0] >= 0) & np.isfinite(decoded).all(-1)
    same = both & (index == truth[..., 0] + 1)
    d = np.linalg.norm(decoded[same] - truth[same][:, 1:], axis=-1)
    sees = (truth[..., 0] >= 0).sum()
    print(f"pixels whose mirror ray meets a screen: {sees}; decoded on the "
          f"same screen: {same.sum()} ({100 * same.sum() / max(sees, 1):.1f} %)")
    print(f"decoded - geometric screen position (screen px): median "
          f"{np.median(d):.4f}, p95 {np.percentile(d, 95):.4f}, max "
          f"{d.max():.4f}; mean offset x {np.mean(decoded[same][:, 0] - truth[same][:, 1]):+.4f}, "
          f"y {np.mean(decoded[same][:, 1] - truth[same][:, 2]):+.4f}")
    return 0 if np.median(d) <= 0.05 else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
