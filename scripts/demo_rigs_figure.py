#!/usr/bin/env python3
"""The README's demo-in-four-rigs figure: the recovered normals of the demo's
coin (640 x 480, Gray code + complements, the demo's lights) in each rig,
labelled with the share of the coin's pixels that got a normal, as
`mesoscan demo` prints it. A development tool (Debian python3-opencv, python3-numpy), not run by
the tests; about a minute.

usage: scripts/demo_rigs_figure.py MESOSCAN WORK_DIR OUT_PNG
"""
import re
import subprocess
import sys

import cv2
import numpy as np

RIGS = [
    ("thesis, parallel", ["--rig", "two-screen", "--sample-tilt-deg", "0"]),
    ("two screens, wedge", ["--rig", "two-screen"]),
    ("laptop", ["--rig", "laptop"]),
    ("27\" monitor (default)", ["--rig", "monitor"]),
]


def main(mesoscan, work, out):
    panels = []
    for i, (label, args) in enumerate(RIGS):
        folder = f"{work}/rig{i}"
        text = subprocess.run([mesoscan, "demo", "--out", folder] + args,
                              check=True, capture_output=True,
                              text=True).stdout
        share = re.search(r"sample coverage: ([0-9.]+) %", text).group(1)
        mean = re.search(r"\| recovered \|(?:[^|]*\|){3}([^|]*)\|",
                         text).group(1).strip()
        image = cv2.imread(f"{folder}/result/normals.png")
        image = cv2.resize(image, (324, 243), interpolation=cv2.INTER_AREA)
        head = np.full((25, 324, 3), 255, np.uint8)
        cv2.putText(head, f"{label}: {share} %, {mean} deg", (4, 17),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1,
                    cv2.LINE_AA)
        panels.append(np.vstack([head, image]))
        print(f"{label}: {share} % of the coin, mean {mean} deg")
    gap = np.full((268, 4, 3), 255, np.uint8)
    row = [panels[0]]
    for p in panels[1:]:
        row += [gap, p]
    cv2.imwrite(out, np.hstack(row))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
