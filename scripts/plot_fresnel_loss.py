#!/usr/bin/python3
"""Loss curve of a neural Fresnel training run (docs/neural-fresnel.md).

Input: the CSV written by `hydra-fourier train-fresnel --loss-csv FILE` (columns step, lr, train_rms,
heldout_rms, heldout_max, seconds). Output: a PNG with the training and held-out spectral RMS errors
(log scale) over the Adam steps, and the learning rate on a second axis.
(`hydra-fourier train-fresnel --plot FILE.png` runs this script, found in the installed layout or the
source tree, tools/data_dir.h.)

Usage: /usr/bin/python3 scripts/plot_fresnel_loss.py LOSS.csv OUT.png [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    rows = list(csv.DictReader(open(sys.argv[1])))
    if not rows:
        print(f"{sys.argv[1]}: no rows", file=sys.stderr)
        return 1
    step = [int(r["step"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    ax.semilogy(step, [float(r["train_rms"]) for r in rows], label="training (mini-batch mean)")
    ax.semilogy(step, [float(r["heldout_rms"]) for r in rows], label="held-out RMS")
    ax.semilogy(step, [float(r["heldout_max"]) for r in rows], ":", label="held-out max")
    ax.set_xlabel("Adam step")
    ax.set_ylabel("spectral RMS error (coefficients, Parseval)")
    ax.grid(True, which="both", alpha=0.3)
    ax2 = ax.twinx()
    ax2.semilogy(step, [float(r["lr"]) for r in rows], color="gray", alpha=0.4, lw=1)
    ax2.set_ylabel("learning rate", color="gray")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(sys.argv[3] if len(sys.argv) > 3 else sys.argv[1], fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    print(f"wrote {sys.argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
