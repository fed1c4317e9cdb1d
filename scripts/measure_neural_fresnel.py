#!/usr/bin/python3
"""Measurements of the neural Fresnel network (docs/neural-fresnel.md, docs/benchmarks.md "Neural Fresnel").

Runs (each behind the command given with --wrap, when given):
  build/bench/bench_neural_fresnel_figure   Figure 3 data (R over angle x wavelength at one thickness:
                                            exact 1 nm | coefficient table | network; whole-domain
                                            error maps) and the renders against spec32 exact
  build/bench/bench_neural_fresnel          the forward pass vs the table look-up (ns per evaluation), once
                                            per SIMD level (HF_SIMD=sse2|avx2|avx512; a level the CPU
                                            lacks is skipped)
then draws out/neural/fig3.png (three images side by side, their storage, the two error maps) and
out/neural/fig3_domain.png (RMS error over lambda for every (theta, d)), and prints the tables as
Markdown (also out/neural/summary.md).

Usage: /usr/bin/python3 scripts/measure_neural_fresnel.py [--build build] [--out out/neural]
         [--wrap CMD] [--spp 64] [--ref-spp 1024] [--thickness 400] [--no-renders] [--nets a.hfnn,b.hfnn]
         [--plot-only] [--docs-figures docs/figures] [--bench-only] [--levels sse2,avx2,avx512]
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, wrap, env=None):
    if wrap:
        cmd = shlex.split(wrap) + cmd
    print("+", " ".join(([f"{k}={v}" for k, v in env.items()] if env else []) + cmd), flush=True)
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, **env) if env else None)
    sys.stdout.write(r.stdout)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        sys.exit(f"failed: {' '.join(cmd)}")
    return r.stdout


def human(b):
    b = float(b)
    for unit in ["B", "KB", "MB", "GB"]:
        if b < 1000 or unit == "GB":
            return f"{b:.1f} {unit}" if unit != "B" else f"{int(b)} B"
        b /= 1000.0


def save(fig, out, name, docs):
    """Writes OUT/NAME and, with docs, the small committed copy DOCS/neural_fresnel_NAME (72 dpi)."""
    fig.tight_layout()
    for path, dpi in [(os.path.join(out, name), None)] + ([(os.path.join(docs, "neural_fresnel_" + name), 72)] if docs else []):
        fig.savefig(path, **({"dpi": dpi} if dpi else {}))
        print(f"wrote {path}")


def figure(out, docs=None):
    """docs: also save small copies (72 dpi) as DOCS/neural_fresnel_fig3.png, neural_fresnel_fig3_domain.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ex = np.loadtxt(os.path.join(out, "fig3_exact.csv"), delimiter=",")
    tb = np.loadtxt(os.path.join(out, "fig3_table.csv"), delimiter=",")
    nn = np.loadtxt(os.path.join(out, "fig3_network.csv"), delimiter=",")
    summary = list(csv.DictReader(open(os.path.join(out, "fig3_summary.csv"))))
    d = summary[0]["thickness_nm"]
    extent = [360, 830, 90, 0]
    vmax = max(ex.max(), tb.max(), nn.max())
    fig, axes = plt.subplots(1, 5, figsize=(17, 3.6), dpi=110)
    for ax, img, row in zip(axes[:3], [ex, tb, nn], summary):
        im = ax.imshow(img, extent=extent, aspect="auto", cmap="magma",
                       norm=matplotlib.colors.PowerNorm(0.4, vmin=0, vmax=vmax))  # shows the fringes beside grazing R -> 1
        ax.set_title(f"{row['what']}\n{int(row['values']):,} values, {human(row['bytes'])}", fontsize=9)
        ax.set_xlabel("wavelength (nm)")
    axes[0].set_ylabel("angle (deg)")
    fig.colorbar(im, ax=axes[2], fraction=0.046)
    emax = max(np.abs(tb - ex).max(), np.abs(nn - ex).max())
    for ax, img, title in [(axes[3], np.abs(tb - ex), "|table - exact|"), (axes[4], np.abs(nn - ex), "|network - exact|")]:
        im = ax.imshow(img, extent=extent, aspect="auto", vmin=0, vmax=emax, cmap="viridis")
        ax.set_title(f"{title}\nmax {img.max():.4f}, RMS {np.sqrt((img ** 2).mean()):.4f}", fontsize=9)
        ax.set_xlabel("wavelength (nm)")
    fig.colorbar(im, ax=axes[4], fraction=0.046)
    fig.suptitle(f"Soap film (eta 1.33, air both sides), R(theta, lambda) at d = {d} nm; "
                 f"M+1 = {summary[1]['coefficients']}; memory: 4 blocks (R, T from both sides)", fontsize=10)
    save(fig, out, "fig3.png", docs)

    et = np.loadtxt(os.path.join(out, "fig3_domain_table_rms.csv"), delimiter=",")
    en = np.loadtxt(os.path.join(out, "fig3_domain_network_rms.csv"), delimiter=",")
    ef = np.loadtxt(os.path.join(out, "fig3_domain_fit_rms.csv"), delimiter=",")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), dpi=110)
    vm = max(et.max(), en.max(), ef.max())
    for ax, img, title in [(axes[0], et, "table vs exact"), (axes[1], en, "network vs exact"),
                           (axes[2], ef, "network vs table (the fit)")]:
        im = ax.imshow(img, extent=[0, 90, 600, 100], aspect="auto", vmin=0, vmax=vm, cmap="viridis")
        ax.set_title(f"RMS over lambda of R: {title}\nmean {img.mean():.4f}, max {img.max():.4f}", fontsize=9)
        ax.set_xlabel("angle (deg)")
    axes[0].set_ylabel("film thickness (nm)")
    fig.colorbar(im, ax=axes[2], fraction=0.046)
    save(fig, out, "fig3_domain.png", docs)
    return summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="out/neural")
    ap.add_argument("--wrap", default="", help="a command that prefixes every program run (e.g. one that keeps other jobs off the machine)")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--thickness", type=float, default=400)
    ap.add_argument("--no-renders", action="store_true")
    ap.add_argument("--nets", default="", help="more .hfnn files for the microbenchmark")
    ap.add_argument("--plot-only", action="store_true", help="redraw the figures from the CSVs of a previous run")
    ap.add_argument("--docs-figures", default="", help="also write small copies of the figures into this folder "
                    "(docs/figures: the committed ones)")
    ap.add_argument("--bench-only", action="store_true", help="only the microbenchmark (no figure, no renders)")
    ap.add_argument("--levels", default="sse2,avx2,avx512", help="SIMD levels of the microbenchmark (HF_SIMD values)")
    a = ap.parse_args()
    out = os.path.join(ROOT, a.out)
    os.makedirs(out, exist_ok=True)
    docs = os.path.join(ROOT, a.docs_figures) if a.docs_figures else None
    if a.plot_only:
        figure(out, docs)
        return
    summary = []
    if not a.bench_only:
        cmd = [os.path.join(a.build, "bench", "bench_neural_fresnel_figure"), "--out", out, "--thickness", str(a.thickness),
               "--spp", str(a.spp), "--ref-spp", str(a.ref_spp)]
        if a.no_renders:
            cmd.append("--no-renders")
        run(cmd, a.wrap)
        summary = figure(out, docs)
    # The microbenchmark once per SIMD level (the forward pass and the table's blend are dispatched).
    med = {}  # level -> {run_name: median}
    for level in [l for l in a.levels.split(",") if l]:
        bj = os.path.join(out, f"bench_neural_fresnel_{level}.json")
        cmd = [os.path.join(a.build, "bench", "bench_neural_fresnel"), "--benchmark_repetitions=5",
               "--benchmark_report_aggregates_only=true", f"--benchmark_out={bj}", "--benchmark_out_format=json"]
        if a.nets:
            cmd += ["--nets", a.nets]
        run(cmd, a.wrap, {"HF_SIMD": level})
        bench = json.load(open(bj))
        used = bench["context"].get("simd", level)
        if not used.startswith(level):  # the CPU lacks it (the kernels fell back): skip
            print(f"(level {level} not available: {used})")
            continue
        med[level] = {b["run_name"]: b for b in bench["benchmarks"] if b.get("aggregate_name") == "median"}

    lines = []
    if summary:
        lines = ["| | values | memory (4 blocks) | RMS / max over (theta, d) of R vs exact |", "|---|---:|---:|---:|"]
    for r in summary:
        lines.append(f"| {r['what']} | {int(r['values']):,} | {human(r['bytes'])} | "
                     f"{float(r['domain_rms_vs_exact']):.4f} / {float(r['domain_max_vs_exact']):.4f} |")
    levels = list(med)
    if levels:
        names = list(med[levels[0]])
        lines += ["", "| evaluation (coefficient domain), ns per evaluation (median of 5) | " + " | ".join(levels) + " |",
                  "|---|" + "---:|" * len(levels)]
        for name in names:
            lines.append(f"| {name} | " + " | ".join(f"{med[l][name]['real_time']:.1f}" if name in med[l] else "" for l in levels) + " |")
        table = [n for n in names if n.startswith("Table/")]
        if table:
            for name in [n for n in names if n.startswith("Network/")]:
                lines.append(f"| {name} / {table[0]} | " + " | ".join(
                    f"{med[l][name]['real_time'] / med[l][table[0]]['real_time']:.2f}x" for l in levels) + " |")
    rp = os.path.join(out, "renders.csv")
    if not a.no_renders and not a.bench_only and os.path.exists(rp):
        lines += ["", f"| integrator | Fresnel | spp | ns / sample | prepare (s) | mean dE vs ref | max dE | dE vs exact model, same seed |"
                  f" bubble coeff. memory |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for r in csv.DictReader(open(rp)):
            lines.append(f"| {r['integrator']} | {r['fresnel']} | {r['spp']} | {float(r['ns_per_sample']):.0f} | {float(r['prepare_seconds']):.2f} | "
                         f"{float(r['mean_dE']):.3f} | {float(r['max_dE']):.2f} | "
                         f"{float(r['mean_dE_vs_exact_same_seed']):.3f} | {human(r['bubble_bytes'])} |")
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "summary.md"), "w").write(text)
    print()
    print(text)


if __name__ == "__main__":
    main()
