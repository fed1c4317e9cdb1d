#!/usr/bin/python3
"""Plots and tables of the control-variate ColorChecker experiment (hydra-fourier cv-chart).

usage: scripts/cv_chart_plot.py [CSV] [--out DIR] [--markdown]
  CSV   default out/cv_chart/cv_chart.csv (written by `hydra-fourier cv-chart`)
  --out folder for the PNGs (default: the CSV's folder)
  --markdown  print the Markdown tables of docs/spectral-cv.md (budget 12; n = 1 and 16 samples)

Writes cv_mean_de.png (the paper's Figure 12: mean ΔE76 over the 24 patches against the number of
samples, one panel per lamp, budget 12), cv_max_de.png (Figure 13: the max over the patches) and
cv_budget.png (mean ΔE at n = 1 and n = 16 against the budget B: wavelength methods B samples,
fourier B coefficients, control variate B - B/3 wavelengths + B/3 coefficients).
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

STYLE = {
    "uniform": ("tab:blue", "-"), "stratified": ("tab:orange", "-"), "hero": ("tab:green", "-"),
    "fourier": ("black", "--"),
    "cv_uniform": ("tab:blue", ":"), "cv_stratified": ("tab:orange", ":"), "cv_hero": ("tab:green", ":"),
    "cv_uniform_est": ("tab:blue", "-."), "cv_stratified_est": ("tab:orange", "-."), "cv_hero_est": ("tab:green", "-."),
    "cvp_uniform": ("tab:purple", ":"), "cvp_stratified": ("tab:red", ":"), "cvp_hero": ("tab:brown", ":"),
}
TABLE = ["uniform", "stratified", "hero", "fourier", "cv_uniform", "cv_stratified", "cv_hero", "cv_stratified_est",
         "cvp_uniform", "cvp_stratified", "cvp_hero"]
ORDER = list(STYLE)


def load(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k in ("budget", "wavelengths", "coefficients", "spp"):
                r[k] = int(r[k])
            for k in ("mean_de", "max_de", "mean_de_se"):
                r[k] = float(r[k])
            rows.append(r)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv", nargs="?", default="out/cv_chart/cv_chart.csv")
    ap.add_argument("--out", default=None)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    rows = load(a.csv)
    out = a.out or os.path.dirname(a.csv)
    os.makedirs(out, exist_ok=True)
    lamps = list(dict.fromkeys(r["lamp"] for r in rows))
    by = defaultdict(list)
    for r in rows:
        by[(r["lamp"], r["method"], r["budget"])].append(r)

    if a.markdown:
        for n in (1, 16):
            print(f"\nMean ΔE76 over the 24 patches, n = {n} sample(s), budget 12 "
                  "(wavelength methods 12 λ, fourier 12 coefficients, cv 8 λ + 4 coefficients)\n")
            methods = [m for m in TABLE if any(k[1] == m for k in by)]
            print("| lamp | " + " | ".join(methods) + " |")
            print("|---" * (len(methods) + 1) + "|")
            for lamp in lamps:
                cells = []
                for m in methods:
                    rs = [r for r in by[(lamp, m, 12)] if r["spp"] == n]
                    cells.append((f"{rs[0]['mean_de']:.3g}" if rs[0]["mean_de"] < 1000 else f"{rs[0]['mean_de']:.0f}") if rs else "")
                print(f"| {lamp} | " + " | ".join(cells) + " |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def panel_grid():
        n = len(lamps)
        cols = min(4, n)
        rws = (n + cols - 1) // cols
        fig, axs = plt.subplots(rws, cols, figsize=(4.2 * cols, 3.4 * rws), squeeze=False)
        return fig, [ax for row in axs for ax in row]

    for key, fname, label in (("mean_de", "cv_mean_de.png", "mean ΔE76 (24 patches)"),
                              ("max_de", "cv_max_de.png", "max ΔE76 (24 patches)")):
        fig, axs = panel_grid()
        for ax, lamp in zip(axs, lamps):
            for m in ORDER:
                rs = sorted(by.get((lamp, m, 12), []), key=lambda r: r["spp"])
                if not rs:
                    continue
                c, ls = STYLE[m]
                ax.loglog([r["spp"] for r in rs], [max(r[key], 1e-4) for r in rs], color=c, ls=ls, label=m)
            ax.set_title(lamp)
            ax.set_xlabel("samples per estimate")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
        for ax in axs[len(lamps):]:
            ax.axis("off")
        axs[0].legend(fontsize=7)
        fig.suptitle("budget 12: wavelength methods 12 λ, fourier 12 coefficients, cv 8 λ + 4 coefficients")
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=90)
        plt.close(fig)

    fig, axs = panel_grid()
    for ax, lamp in zip(axs, lamps):
        for m in ORDER:
            if m.endswith("_est"):
                continue
            pts = sorted((r["budget"], r["mean_de"]) for k, v in by.items() if k[0] == lamp and k[1] == m
                         for r in v if r["spp"] == 1)
            if not pts:
                continue
            c, ls = STYLE[m]
            ax.loglog([p[0] for p in pts], [max(p[1], 1e-4) for p in pts], color=c, ls=ls, marker="o", ms=3, label=m)
        ax.set_title(lamp)
        ax.set_xlabel("budget B (λ samples or coefficients per sample)")
        ax.set_ylabel("mean ΔE76, n = 1")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axs[len(lamps):]:
        ax.axis("off")
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cv_budget.png"), dpi=90)
    plt.close(fig)
    print(f"wrote {out}/cv_mean_de.png, cv_max_de.png, cv_budget.png", file=sys.stderr)


if __name__ == "__main__":
    main()
