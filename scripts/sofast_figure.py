#!/usr/bin/env python3
"""The README's SOFAST figure: mesoscan's slopes of the real facet next to
OpenCSP's, and their difference. A development tool (Debian python3-h5py,
python3-matplotlib, python3-numpy), not run by the tests.

usage: scripts/sofast_figure.py RESULT_DIR EXPECTED_H5 OUT_PNG
  RESULT_DIR   `mesoscan recover` output of an `import sofast` capture
  EXPECTED_H5  OpenCSP's results for the same display model
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(result, expected, out):
    f = h5py.File(expected, "r")
    facet = "DataSofastCalculation/facet/facet_000/"
    mask = f[facet + "CalculationImageProcessingFacet/mask_processed"][()]
    slopes = f[facet + "SlopeSolverData/slopes_facet_xy"][()]
    theirs = np.full(mask.shape + (2,), np.nan)
    theirs[mask] = slopes.T
    ours = np.load(result + "/slopes.npy")
    # OpenCSP's slopes are in its aligned facet frame, ours in the sample
    # frame: compare their spatial variation (each minus its mean).
    fig, axes = plt.subplots(2, 3, figsize=(13, 5.6), constrained_layout=True)
    for a, name in enumerate(["dz/dx", "dz/dy"]):
        o = ours[..., a] - np.nanmean(ours[..., a][mask])
        t = theirs[..., a] - np.nanmean(theirs[..., a][mask])
        lim = np.nanpercentile(np.abs(t), 99)
        for c, (img, title) in enumerate(
            [(o, "mesoscan"), (t, "OpenCSP"), (o - t, "difference")]
        ):
            v = lim if c < 2 else lim / 10
            im = axes[a, c].imshow(img * 1000, cmap="RdBu", vmin=-v * 1000, vmax=v * 1000)
            axes[a, c].set_title(f"{title} {name}, mrad", fontsize=10)
            axes[a, c].axis("off")
            fig.colorbar(im, ax=axes[a, c], shrink=0.8)
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
