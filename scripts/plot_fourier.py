#!/usr/bin/python3
"""Plots and tables from bench_scenes CSVs (Debian python3-numpy/matplotlib).

usage: scripts/plot_fourier.py OUT_DIR [OUT_DIR ...]
Each OUT_DIR is a bench_scenes --out folder (table.csv, spp.csv, m.csv); writes spp.png,
de_vs_time.png, m.png into it and prints Markdown tables (for docs/benchmarks.md).
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    for out in sys.argv[1:]:
        name = os.path.basename(os.path.normpath(out))
        table = read(os.path.join(out, "table.csv"))
        if table:
            print(f"\n### {name}: Table 1 (64 spp)\n")
            print("| config | time s | mean ΔE76 | PSNR dB | mean colour deviation R/G/B |")
            print("|---|---|---|---|---|")
            for r in table:
                dev = "/".join(f"{100*float(r[k]):+.2f}%" for k in ("mean_dev_r", "mean_dev_g", "mean_dev_b"))
                print(f"| {r['config']} | {float(r['seconds']):.3f} | {float(r['mean_dE']):.3f} | "
                      f"{float(r['psnr']):.2f} | {dev} |")
        spp = read(os.path.join(out, "spp.csv"))
        if spp:
            fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
            for cfg in sorted({r["config"] for r in spp}):
                rows = [r for r in spp if r["config"] == cfg]
                s = [int(r["spp"]) for r in rows]
                de = [float(r["mean_dE"]) for r in rows]
                ps = [float(r["psnr"]) for r in rows]
                t = [float(r["seconds"]) for r in rows]
                ax[0].loglog(s, de, "o-", label=cfg)
                ax[1].semilogx(s, ps, "o-", label=cfg)
                ax[2].loglog(t, de, "o-", label=cfg)
            ax[0].set_xlabel("spp"); ax[0].set_ylabel("mean CIE76 ΔE"); ax[0].set_title(f"{name}: ΔE vs spp")
            ax[1].set_xlabel("spp"); ax[1].set_ylabel("PSNR dB"); ax[1].set_title("PSNR vs spp")
            ax[2].set_xlabel("wall time s"); ax[2].set_ylabel("mean CIE76 ΔE"); ax[2].set_title("ΔE vs time")
            for a in ax:
                a.grid(True, which="both", alpha=0.3); a.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, "spp.png"), dpi=110)
            plt.close(fig)
            print(f"\n### {name}: ΔE / PSNR against spp\n")
            cfgs = sorted({r["config"] for r in spp})
            print("| spp | " + " | ".join(f"{c} ΔE / PSNR / s" for c in cfgs) + " |")
            print("|---|" + "---|" * len(cfgs))
            for sv in sorted({int(r["spp"]) for r in spp}):
                cells = []
                for c in cfgs:
                    rr = [r for r in spp if r["config"] == c and int(r["spp"]) == sv]
                    cells.append(f"{float(rr[0]['mean_dE']):.2f} / {float(rr[0]['psnr']):.1f} / {float(rr[0]['seconds']):.2f}" if rr else "")
                print(f"| {sv} | " + " | ".join(cells) + " |")
            # equal-ΔE speed-up of fourier over spec32, interpolated on the log-log ΔE(time) curves
            import numpy as np
            def curve(c):
                rr = sorted((float(r["seconds"]), float(r["mean_dE"])) for r in spp if r["config"] == c)
                return np.array([x for x, _ in rr]), np.array([y for _, y in rr])
            if "fourier" in cfgs and "spec32" in cfgs:
                tf, ef = curve("fourier")
                ts, es = curve("spec32")
                lo, hi = max(ef.min(), es.min()), min(ef.max(), es.max())
                print("\nequal-ΔE time ratio spec32 / fourier (log-log interpolation):")
                for target in np.geomspace(lo, hi, 5):
                    t1 = np.exp(np.interp(np.log(target), np.log(ef[::-1]), np.log(tf[::-1])))
                    t2 = np.exp(np.interp(np.log(target), np.log(es[::-1]), np.log(ts[::-1])))
                    print(f"  ΔE {target:.3f}: fourier {t1:.3f} s, spec32 {t2:.3f} s, ratio {t2/t1:.2f}")
        m = read(os.path.join(out, "m.csv"))
        if m:
            n = [int(r["coefficients"]) for r in m]
            de = [float(r["mean_dE"]) for r in m]
            fig, ax = plt.subplots(figsize=(5.5, 4))
            ax.plot(n, de, "o-")
            ax.set_xlabel("M+1"); ax.set_ylabel("mean CIE76 ΔE vs reference"); ax.set_title(f"{name}: ΔE vs M")
            ax.grid(True, alpha=0.3)
            fig.tight_layout(); fig.savefig(os.path.join(out, "m.png"), dpi=110); plt.close(fig)
            print(f"\n### {name}: ΔE against M+1 (64 spp)\n")
            print("| M+1 | time s | mean ΔE76 | PSNR | mean colour deviation R/G/B |")
            print("|---|---|---|---|---|")
            for r in m:
                dev = "/".join(f"{100*float(r[k]):+.2f}%" for k in ("mean_dev_r", "mean_dev_g", "mean_dev_b"))
                print(f"| {r['coefficients']} | {float(r['seconds']):.3f} | {float(r['mean_dE']):.3f} | {float(r['psnr']):.2f} | {dev} |")


if __name__ == "__main__":
    main()
