#!/usr/bin/env python3
"""The README's sketch of a camera-above-screen rig, drawn in perspective
from a setup.json that `mesoscan setup camera-above-screen` wrote: the
monitor showing a Gray-code stripe pattern, the webcam on top of it, the
sample on a tilted stand in front, the camera's ray to the sample's centre
and its mirror reflection to the screen. A development tool (Debian
python3-opencv, python3-numpy), not run by the tests.

usage: scripts/rig_sketch.py SETUP_JSON OUT_PNG
"""
import json
import sys

import cv2
import numpy as np

W, H = 960, 600


def look_at(eye, target):
    f = target - eye
    f /= np.linalg.norm(f)
    r = np.cross(f, [0, 1, 0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    return eye, np.stack([r, u, f])


class View:
    def __init__(self, eye, target, focal):
        self.eye, self.rot = look_at(np.array(eye, float),
                                     np.array(target, float))
        self.focal = focal

    def __call__(self, points):
        p = (np.atleast_2d(points) - self.eye) @ self.rot.T
        x = W / 2 + self.focal * p[:, 0] / p[:, 2]
        y = H / 2 - self.focal * p[:, 1] / p[:, 2]
        return np.stack([x, y], 1).astype(np.float32)


def poly(img, view, points, colour, edge=(40, 40, 40)):
    q = np.round(view(points) * 8).astype(np.int32)
    cv2.fillPoly(img, [q], colour, cv2.LINE_AA, shift=3)
    cv2.polylines(img, [q], True, edge, 1, cv2.LINE_AA, shift=3)


def box(img, view, lo, hi, colour):
    """An axis-aligned box, its three faces toward the viewer shaded."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = np.array(colour, float)
    poly(img, view, [[x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1]],
         tuple(c))  # top
    poly(img, view, [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]],
         tuple(c * 0.8))  # front
    poly(img, view, [[x0, y0, z0], [x0, y0, z1], [x0, y1, z1], [x0, y1, z0]],
         tuple(c * 0.65))  # left


def label(img, text, at, colour=(30, 30, 30)):
    cv2.putText(img, text, (int(at[0]), int(at[1])), cv2.FONT_HERSHEY_SIMPLEX,
                0.5, colour, 1, cv2.LINE_AA)


def main(setup_path, out):
    setup = json.load(open(setup_path))
    screen = setup["screens"][0]
    t = np.array(screen["camera_from_screen"])
    rot, shift = t[:3, :3], t[:3, 3]
    pitch = screen["pixel_pitch_mm"][0]
    sw, sh = screen["width_px"] * pitch, screen["height_px"] * pitch

    # Drawing frame: x along the screen, y up, z from the screen toward the
    # sample (the screen's frame with y and z turned round).
    def world(p_in_camera):
        p = rot.T @ (np.asarray(p_in_camera, float) - shift)
        return np.array([p[0], -p[1], -p[2]])

    def world_dir(d_in_camera):
        d = rot.T @ np.asarray(d_in_camera, float)
        return np.array([d[0], -d[1], -d[2]])

    cam = world([0, 0, 0])
    point = world(setup["sample"]["point"])
    normal = world_dir(setup["sample"]["normal"])
    desk = -sh - 110  # the monitor's foot stands 110 mm below its panel
    view = View(cam + [-620, 260, 900], [sw / 2, -sh / 2 - 40, 80], 640)
    img = np.full((H, W, 3), 246, np.uint8)

    # Desk, monitor foot and neck, back of the panel, bezel, lit screen.
    poly(img, view, [[-200, desk, -250], [sw + 200, desk, -250],
                     [sw + 200, desk, 520], [-200, desk, 520]],
         (170, 200, 222), (150, 170, 190))
    box(img, view, [sw / 2 - 130, desk, -160], [sw / 2 + 130, desk + 12, -20],
        (70, 70, 74))
    box(img, view, [sw / 2 - 30, desk + 12, -100],
        [sw / 2 + 30, -sh / 2, -70], (80, 80, 84))
    box(img, view, [-14, -sh - 14, -40], [sw + 14, 14, 0], (60, 60, 64))
    pattern = np.zeros((360, 640, 3), np.uint8)
    for i in range(8):  # a Gray-code bit: stripes of one width
        if (i + 1) % 4 >= 2:
            pattern[:, i * 80:(i + 1) * 80] = 235
    corners = view(np.array([[0, 0, 1], [sw, 0, 1], [sw, -sh, 1],
                             [0, -sh, 1]], float))
    warp = cv2.getPerspectiveTransform(
        np.float32([[0, 0], [640, 0], [640, 360], [0, 360]]), corners)
    lit = cv2.warpPerspective(pattern, warp, (W, H))
    inside = cv2.warpPerspective(np.full((360, 640), 255, np.uint8), warp,
                                 (W, H)) > 128
    img[inside] = lit[inside]

    # The sample's stand: a box up to just below the sample, a wedge on it
    # that turns the sample toward the screen.
    top = point[1] - 12
    box(img, view, [point[0] - 45, desk, point[2] - 45],
        [point[0] + 45, top - 12, point[2] + 45], (95, 125, 160))
    u = np.cross(normal, [1, 0, 0])
    u /= np.linalg.norm(u)
    ring = [point + 32 * (np.cos(a) * np.array([1, 0, 0]) + np.sin(a) * u)
            for a in np.linspace(0, 2 * np.pi, 48, endpoint=False)]
    poly(img, view, [p - 8 * normal for p in ring], (120, 120, 125))
    poly(img, view, ring, (205, 205, 210), (90, 90, 95))

    # The webcam on the panel's top edge, its lens toward the sample.
    box(img, view, cam - [40, 12, 20], cam + [40, 14, 18], (35, 35, 38))
    lens = view(cam + [0, 0, 19])[0]
    cv2.circle(img, (int(lens[0]), int(lens[1])), 6, (120, 90, 60), -1,
               cv2.LINE_AA)

    # The camera's ray to the sample's centre and its mirror reflection.
    v = point - cam
    v /= np.linalg.norm(v)
    r = v - 2 * v.dot(normal) * normal
    hit = point + r * (-point[2] / r[2])
    for a, b in [(cam + [0, 0, 19], point), (point, hit)]:
        pa, pb = view(np.array([a, b]))
        cv2.line(img, tuple(map(int, pa)), tuple(map(int, pb)), (0, 170, 255),
                 2, cv2.LINE_AA)
    ph = view(hit)[0]
    cv2.circle(img, (int(ph[0]), int(ph[1])), 5, (0, 170, 255), -1,
               cv2.LINE_AA)

    tilt = np.degrees(np.arcsin(abs(normal[1])))
    inch = np.hypot(sw, sh) / 25.4
    pc = view(cam)[0]
    label(img, "webcam", pc + [-30, -22])
    ps = view(point)[0]
    label(img, f"sample, leaning back {tilt:.1f} deg", ps + [80, 40])
    label(img, "(its face up, toward the camera)", ps + [80, 58])
    label(img, f'{inch:.0f}" monitor, {screen["width_px"]}x'
          f'{screen["height_px"]}, showing a pattern;', (20, H - 60))
    label(img, f"sample {-point[2] if point[2] < 0 else point[2]:.0f} mm "
          "in front of the screen,", (20, H - 40))
    label(img, f"{cam[1] - point[1]:.0f} mm below the camera; "
          "orange: the camera's ray and its reflection", (20, H - 20))
    cv2.imwrite(out, img)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])
