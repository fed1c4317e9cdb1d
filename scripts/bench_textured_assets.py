#!/usr/bin/python3
"""Benchmarks the integrators on textured glTF assets: wall time, peak memory, the chosen M and the
colour error against a spec32 reference.

  /usr/bin/python3 scripts/bench_textured_assets.py [--models DIR ...] [--list WaterBottle,Sponza]
        [--spp 64] [--ref-spp 4*SPP] [--size N] [--integrators spectral,fourier,spec32]
        [--repeat 1] [--threads N] [--exe build/tools/hydra-fourier] [--out out/bench/textured_assets]

Each model NAME is looked up in every --models DIR (default: scenes/gltf_samples, where this
repository vendors a reduced WaterBottle with 256 x 256 textures; add a folder holding the Khronos
sample models for the full-size ones, e.g. WaterBottle, DamagedHelmet, Sponza) as
DIR/NAME/glTF-Binary/NAME.glb, DIR/NAME/glTF/NAME.gltf, DIR/NAME/glTF-Embedded/NAME.gltf,
DIR/NAME/NAME.gltf|glb or DIR/NAME.gltf|glb, in that order. A listed model that no DIR holds is
reported as missing, not as a failure.

For each model the script renders a spec32 reference at --ref-spp with its own seed, then every
integrator at --spp with another seed (with --repeat N the integrators are run round-robin N times
and the median wall time is kept), all at the same square size (default 128 x 128 for
WaterBottle and DamagedHelmet, 256 x 256 for every other model; --size N for all) and the model's
own camera and lights. Per render it records
  * wall: seconds measured by this script around the renderer's process (start-up, loading and
    writing included); the fourier / spectral ratios use this time;
  * the renderer's summary: its `time` line, in either of its forms ("R s render, P s prepare, L s
    load" or "W s wall: a load, b textures, ..."), every phase by name; its `peak memory`;
  * max RSS: /usr/bin/time -v's "Maximum resident set size", where /usr/bin/time exists;
  * M+1 and whether it was chosen automatically (the `integrator` line), the `auto M` line;
  * mean and max dE76 and PSNR of the image against the reference (`hydra-fourier compare --json`).
The renders at --spp of spectral and spec32 against the same reference give the noise level that
the fourier error is to be read against.

Output: a table on stdout; OUT/results.csv, OUT/results.json; OUT/<NAME>__<integrator>.exr and
OUT/<NAME>__reference.exr; OUT/textured_assets.png (bars of wall, peak memory and dE per model and
integrator) when matplotlib is installed.
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

from render_gltf_samples import find_model  # the same model folders and file names

DEFAULT_LIST = ["WaterBottle", "Sponza"]
DEFAULT_SIZE = {"WaterBottle": 128, "DamagedHelmet": 128}
OTHER_SIZE = 256
REF_SEED, SEED = 7919, 1
TIME_BIN = "/usr/bin/time"


def parse_time_line(line):
    """The phases of the summary's `time` line as {name: seconds}; 'wall' when the line gives it.

    Accepts "0.01 s render, 0.02 s prepare, 2.04 s load" and
    "0.07 s wall: 0.02 load, 0.02 textures, 0.02 acceleration, 0.00 M choice, ..., 0.00 other"."""
    phases = {}
    body = line.strip()
    m = re.match(r"([\d.]+)\s*s\s+wall\s*:?\s*(.*)$", body)
    if m:
        phases["wall"] = float(m.group(1))
        body = m.group(2)
    for item in body.split(","):
        m = re.match(r"\s*([\d.]+)\s*(?:s\b)?\s*([A-Za-z][A-Za-z _-]*?)\s*$", item)
        if m:
            phases[m.group(2).strip().replace(" ", "_")] = float(m.group(1))
    return phases


def parse_summary(stdout):
    """What the render summary (stdout) says: phases, peak memory, M+1, the auto M line."""
    r = {}
    for line in stdout.splitlines():
        key, _, rest = line.partition(" ")
        rest = rest.strip()
        if line.startswith("time ") or line.startswith("time\t"):
            r["phases"] = parse_time_line(rest)
            r["time_line"] = rest
        elif line.startswith("peak memory"):
            m = re.search(r"([\d.]+)\s*(KiB|MiB|GiB)", line)
            if m:
                r["peak_mib"] = float(m.group(1)) * {"KiB": 1 / 1024, "MiB": 1, "GiB": 1024}[m.group(2)]
        elif key == "integrator":
            r["integrator_line"] = rest
            m = re.search(r"M\+1\s*=\s*(\d+)", rest)
            if m:
                r["m_plus_1"] = int(m.group(1))
                r["m_auto"] = "(auto)" in rest
        elif line.startswith("auto M"):
            r["auto_m_line"] = line[len("auto M"):].strip()
            m = re.search(r"worst dE76\s+([\d.]+)", line)
            if m:
                r["auto_m_worst_de"] = float(m.group(1))
    return r


def render(exe, path, out, size, spp, integrator, seed, threads):
    cmd = [exe, "-in", path, "-out", out, "-width", str(size), "-height", str(size), "-spp", str(spp),
           "-integrator", integrator, "--seed", str(seed)]
    if threads:
        cmd += ["--threads", str(threads)]
    rss_file = None
    if os.access(TIME_BIN, os.X_OK):
        fd, rss_file = tempfile.mkstemp(prefix="bench-time-", suffix=".txt")
        os.close(fd)
        cmd = [TIME_BIN, "-v", "-o", rss_file] + cmd
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    r = {"status": "ok" if p.returncode == 0 else "error", "exit": p.returncode, "wall_s": wall}
    r.update(parse_summary(p.stdout))
    if rss_file:
        with open(rss_file) as f:
            m = re.search(r"Maximum resident set size \(kbytes\):\s*(\d+)", f.read())
        os.unlink(rss_file)
        if m:
            r["max_rss_mib"] = int(m.group(1)) / 1024
    if p.returncode != 0:
        lines = [l for l in p.stderr.strip().splitlines() if not l.startswith("\tCommand")]
        r["error"] = lines[-1] if lines else f"exit {p.returncode}"
    return r


def compare(exe, ref, img):
    p = subprocess.run([exe, "compare", ref, img, "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        return {"compare_error": (p.stderr or p.stdout).strip().splitlines()[-1:]}
    j = json.loads(p.stdout)
    return {"mean_de": j["mean_delta_e"], "max_de": j["max_delta_e"], "psnr": j["psnr"]}


def fmt(v, spec):
    return "–" if v is None else format(v, spec)


def print_table(rows):
    head = ("model", "integrator", "size", "spp", "M+1", "wall s", "summary: wall / load / textures / M choice / prepare / render s",
            "peak MiB", "max RSS MiB", "mean dE", "max dE", "PSNR dB", "wall f/s", "peak f/s")
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join("---" for _ in head) + "|")
    for r in rows:
        if r["status"] != "ok":
            print("| " + " | ".join((r["model"], r.get("integrator", "–"), r["status"] + ": " + r.get("error", ""))
                                    + ("",) * (len(head) - 3)) + " |")
            continue
        ph = r.get("phases", {})
        summ = " / ".join(fmt(ph.get(k), ".2f") for k in ("wall", "load", "textures", "M_choice", "prepare", "render"))
        m = (str(r["m_plus_1"]) + (" auto" if r.get("m_auto") else "")) if "m_plus_1" in r else "–"
        cells = (r["model"], r["integrator"] + (" (reference)" if r.get("reference") else ""),
                 f"{r['size']}²" if "size" in r else "–", str(r.get("spp", "–")), m,
                 fmt(r.get("wall_s"), ".2f"), summ, fmt(r.get("peak_mib"), ".0f"), fmt(r.get("max_rss_mib"), ".0f"),
                 fmt(r.get("mean_de"), ".3f"), fmt(r.get("max_de"), ".2f"), fmt(r.get("psnr"), ".2f"),
                 fmt(r.get("wall_ratio_vs_spectral"), ".2f"), fmt(r.get("peak_ratio_vs_spectral"), ".2f"))
        print("| " + " | ".join(cells) + " |")


def plot(rows, out_dir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    ok = [r for r in rows if r["status"] == "ok" and not r.get("reference")]
    models = sorted({r["model"] for r in ok}, key=[r["model"] for r in ok].index)
    integs = sorted({r["integrator"] for r in ok}, key=[r["integrator"] for r in ok].index)
    if not models:
        return None
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    width = 0.8 / max(1, len(integs))
    for ax, key, label in zip(axes, ("wall_s", "peak_mib", "mean_de"),
                              ("wall time (s)", "peak memory (MiB)", "mean dE76 vs spec32 reference")):
        for k, integ in enumerate(integs):
            vals = [next((r.get(key) or 0 for r in ok if r["model"] == m and r["integrator"] == integ), 0)
                    for m in models]
            ax.bar([i + k * width for i in range(len(models))], vals, width, label=integ)
        ax.set_xticks([i + width * (len(integs) - 1) / 2 for i in range(len(models))])
        ax.set_xticklabels(models)
        ax.set_title(label, fontsize=10)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(out_dir, "textured_assets.png")
    fig.savefig(out, dpi=110)
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--models", action="append", default=[], help="a folder of models (repeatable)")
    ap.add_argument("--list", default=",".join(DEFAULT_LIST), help="model names, comma-separated")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, help="spp of the spec32 reference (default 4 x --spp)")
    ap.add_argument("--size", type=int, help="image width = height for every model (default: 128 for "
                                             "WaterBottle and DamagedHelmet, 256 for the others)")
    ap.add_argument("--integrators", default="spectral,fourier,spec32")
    ap.add_argument("--repeat", type=int, default=1, help="renders per integrator; the median wall time is kept")
    ap.add_argument("--threads", type=int, help="--threads of the renderer (default: all cores)")
    ap.add_argument("--exe", default=os.path.join(root, os.environ.get("HF_BUILD_DIR", "build"), "tools", "hydra-fourier"))
    ap.add_argument("--out", default=os.path.join(root, "out", "bench", "textured_assets"))
    a = ap.parse_args()
    ref_spp = a.ref_spp or 4 * a.spp
    integrators = [s for s in a.integrators.split(",") if s]
    dirs = []
    for d in (a.models or [os.path.join(root, "scenes", "gltf_samples")]):
        if os.path.realpath(d) not in [os.path.realpath(x) for x in dirs]:
            dirs.append(d)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for name in [s for s in a.list.split(",") if s]:
        path = find_model(name, dirs)
        if not path:
            rows.append({"model": name, "status": "missing", "error": "not found in " + ", ".join(dirs)})
            print(f"{name}: not found in {', '.join(dirs)}", flush=True)
            continue
        size = a.size or DEFAULT_SIZE.get(name, OTHER_SIZE)
        ref = os.path.join(a.out, f"{name}__reference.exr")
        print(f"{name}: {path}, {size}x{size}; spec32 reference at {ref_spp} spp ...", flush=True)
        rr = render(a.exe, path, ref, size, ref_spp, "spec32", REF_SEED, a.threads)
        rr.update({"model": name, "path": path, "integrator": "spec32", "reference": True, "size": size,
                   "spp": ref_spp, "seed": REF_SEED})
        rows.append(rr)
        if rr["status"] != "ok":
            print(f"  reference failed: {rr.get('error')}", flush=True)
            continue
        runs = {i: [] for i in integrators}
        for rep in range(a.repeat):
            for integ in integrators:
                img = os.path.join(a.out, f"{name}__{integ}.exr")
                r = render(a.exe, path, img, size, a.spp, integ, SEED, a.threads)
                runs[integ].append(r)
                print(f"  {integ:9s} run {rep + 1}/{a.repeat}: {r['status']} {r['wall_s']:.2f} s wall"
                      + (f", {r['peak_mib']:.0f} MiB" if "peak_mib" in r else "")
                      + (f", M+1 = {r['m_plus_1']}" if "m_plus_1" in r else "")
                      + (f": {r.get('error')}" if r["status"] != "ok" else ""), flush=True)
        by_integ = {}
        for integ in integrators:
            done = [r for r in runs[integ] if r["status"] == "ok"]
            r = dict(done[-1] if done else runs[integ][-1])
            if done:
                r["wall_s"] = statistics.median(x["wall_s"] for x in done)
                r["wall_runs_s"] = [x["wall_s"] for x in done]
                r.update(compare(a.exe, ref, os.path.join(a.out, f"{name}__{integ}.exr")))
            r.update({"model": name, "path": path, "integrator": integ, "size": size, "spp": a.spp, "seed": SEED})
            by_integ[integ] = r
            rows.append(r)
        s, f = by_integ.get("spectral"), by_integ.get("fourier")
        if s and f and s["status"] == f["status"] == "ok":
            f["wall_ratio_vs_spectral"] = f["wall_s"] / s["wall_s"]
            sp = s.get("peak_mib", s.get("max_rss_mib"))
            fp = f.get("peak_mib", f.get("max_rss_mib"))
            if sp and fp:
                f["peak_ratio_vs_spectral"] = fp / sp
    print()
    print_table(rows)
    with open(os.path.join(a.out, "results.json"), "w") as fh:
        json.dump(rows, fh, indent=1)
    cols = ["model", "integrator", "reference", "status", "size", "spp", "seed", "m_plus_1", "m_auto", "wall_s",
            "summary_wall_s", "load_s", "textures_s", "m_choice_s", "prepare_s", "render_s", "peak_mib", "max_rss_mib", "mean_de",
            "max_de", "psnr", "wall_ratio_vs_spectral", "peak_ratio_vs_spectral", "auto_m_worst_de", "time_line",
            "path", "error"]
    with open(os.path.join(a.out, "results.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for r in rows:
            ph = r.get("phases", {})
            flat = dict(r, summary_wall_s=ph.get("wall"), load_s=ph.get("load"), textures_s=ph.get("textures"),
                        m_choice_s=ph.get("M_choice"), prepare_s=ph.get("prepare"), render_s=ph.get("render"))
            w.writerow(["" if flat.get(c) is None else flat.get(c) for c in cols])
    png = plot(rows, a.out)
    print(f"\nresults: {os.path.join(a.out, 'results.csv')}, results.json"
          + (f", {png}" if png else " (no plot: matplotlib is not installed)"))
    return 0 if all(r["status"] == "ok" for r in rows if r["status"] != "missing") else 1


if __name__ == "__main__":
    sys.exit(main())
