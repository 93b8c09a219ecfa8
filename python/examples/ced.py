#!/usr/bin/env python3
"""A CED plot of the shipped ASM on held-out HELEN faces, with mien's Python module and matplotlib.

NME over the outer eye corners from the largest detected face of each photo (mien-asm-fit
--match-truth takes the detection that matches the annotation instead, the 300-W protocol), a
photo without a face counted as a failure, the curve up to 0.08 and its area (AUC@0.08).

usage: ced.py DATA OUT.png [N]   (DATA: the shared data folder; N: how many held-out faces, all
                                  when absent; needs python3-matplotlib)
"""
import pathlib
import sys

import numpy as np

import mien


def held_out_errors(data, count=None):
    """NME of the first `count` held-out HELEN faces (all when None), infinite where none is found.

    The project's split (scripts/split_helen.sh): every 10th image of helen68/trainset.
    """
    images = sorted((pathlib.Path(data) / "helen68" / "trainset").glob("*.jpg"))[::10][:count]
    landmarker = mien.Landmarker()
    errors = []
    for image in images:
        truth = mien.read_pts(str(image.with_suffix(".pts")))
        pred = landmarker.fit(mien.read_image(str(image)))
        errors.append(np.inf if pred is None else mien.nme(pred, truth))
    return np.array(errors)


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data, out = sys.argv[1], sys.argv[2]
    count = int(sys.argv[3]) if len(sys.argv) > 3 else None
    errors = np.sort(held_out_errors(data, count))
    limit = 0.08
    x = np.linspace(0, limit, 161)
    ced = [(errors <= t).mean() for t in x]
    auc = np.trapz(ced, x) / limit
    found = np.isfinite(errors)
    plt.figure(figsize=(5, 4))
    plt.plot(x, ced, label=f"mien ASM (AUC@{limit} {auc:.3f})")
    plt.xlabel("NME (outer eye corners)")
    plt.ylabel("fraction of faces")
    plt.xlim(0, limit)
    plt.ylim(0, 1)
    plt.grid(alpha=0.3)
    plt.legend(loc="upper left")
    plt.title(f"{len(errors)} held-out HELEN faces")
    plt.tight_layout()
    plt.savefig(out, dpi=150)
    print(f"{len(errors)} faces, {found.sum()} found, median NME {np.median(errors):.4f}, "
          f"AUC@{limit} {auc:.3f}, failures {(errors > limit).mean():.3f}; wrote {out}")


if __name__ == "__main__":
    main()
