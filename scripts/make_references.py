#!/usr/bin/python3
"""Render the regression references in tests/data/references/ with the project's own CLI.

    /usr/bin/python3 scripts/make_references.py [--exe build-reg/tools/hydra-fourier] [--only NAME,...]
                                       [--spp N] [--no-noise] [--dry-run] [--readme-only]

For every reference (table REFERENCES below) this runs

    hydra-fourier -in SCENE [-scn_dir DIR] -out tests/data/references/NAME.exr
                  -integrator INTEG -spp SPP -width W -height H --seed SEED

each prefixed by the command in the environment variable HF_WRAP when it is set (for example a
wrapper that keeps other jobs off the machine while it renders). Unless --no-noise is given it then renders the same scene a second time with seed
SEED + 1000 into a temporary folder and measures the reference's own noise with
`hydra-fourier compare --json` (mean/max ΔE76, PSNR between two independent references; the
noise of ONE reference against the true image is about 1/√2 of that). The results, command lines
and timings are written to tests/data/references/README.md and references.json.

The tests (tests/regression/test_regression.cpp) read NAME.exr and render the same scene at the
same size with the same integrator at low spp; changing a scene, the size or the integrator here
means changing the test's table too. Python 3 standard library only (numpy is not needed).
"""
import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_summary import time_phases  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT_DIR = os.path.join(ROOT, "tests", "data", "references")
WRAP = shlex.split(os.environ.get("HF_WRAP", ""))

# name, scene (relative to the repository root), scn_dir (or None), integrator, width, height, spp, seed
REFERENCES = [
    ("hc3_spectral_cornell_conductor", "scenes/hydracore3/test_spectral/spectral_cornell_conductor.xml",
     "scenes/hydracore3", "spec32", 64, 64, 4096, 101),
    ("hc3_test_035", "scenes/hydracore3/test_035/statex_00001.xml", None, "spec32", 64, 48, 4096, 102),
    ("hc3_test_228", "scenes/hydracore3/test_228/statex_00001.xml", None, "spec32", 64, 64, 4096, 103),
    ("cornell", "scenes/cornell/cornell.xml", None, "spec32", 64, 64, 4096, 104),
    ("scene1_lamps", "scenes/fourier/scene1_lamps.xml", None, "spec32", 64, 64, 4096, 105),
    ("scene2_peaks", "scenes/fourier/scene2_peaks.xml", None, "spec32", 64, 64, 4096, 106),
]
NOISE_SEED_OFFSET = 1000


def command(exe, ref, out, seed, spp):
    name, scene, scn_dir, integ, w, h, _, _ = ref
    cmd = [exe, "-in", scene]
    if scn_dir:
        cmd += ["-scn_dir", scn_dir]
    cmd += ["-out", out, "-integrator", integ, "-spp", str(spp), "-width", str(w), "-height", str(h),
            "--seed", str(seed)]
    return cmd


def run_locked(cmd, dry):
    """Runs cmd (behind HF_WRAP); returns (render seconds, stdout). The time is the render phase of
    the CLI's own summary `time` line (so time spent in the wrapper is not counted). Fails loudly on
    a non-zero exit."""
    full = WRAP + cmd
    print("+ " + " ".join(full), flush=True)
    if dry:
        return 0.0, ""
    p = subprocess.run(full, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"make_references.py: command failed ({p.returncode}):\n{p.stdout}{p.stderr}")
    t = time_phases(p.stdout)
    if not t or "render" not in t:
        sys.exit(f"make_references.py: no 'time ... render' line in the output:\n{p.stdout}")
    return t["render"], p.stdout


def compare(exe, a, b):
    p = subprocess.run([exe, "compare", a, b, "--json"], cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"make_references.py: compare failed:\n{p.stdout}{p.stderr}")
    return json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build-reg", "tools", "hydra-fourier"),
                    help="hydra-fourier executable (default build-reg/tools/hydra-fourier)")
    ap.add_argument("--only", default="", help="comma-separated reference names (default: all)")
    ap.add_argument("--spp", type=int, default=0, help="override every reference's spp (for trials)")
    ap.add_argument("--no-noise", action="store_true", help="skip the second render / noise measurement")
    ap.add_argument("--dry-run", action="store_true", help="print the commands only")
    ap.add_argument("--readme-only", action="store_true", help="rewrite README.md from references.json only")
    args = ap.parse_args()
    if args.readme_only:
        with open(os.path.join(OUT_DIR, "references.json")) as f:
            write_readme(json.load(f))
        return
    exe = os.path.abspath(args.exe)
    if not args.dry_run and not os.access(exe, os.X_OK):
        sys.exit(f"make_references.py: {exe}: not an executable (build the hydra-fourier target first)")
    only = set(filter(None, args.only.split(",")))
    unknown = only - {r[0] for r in REFERENCES}
    if unknown:
        sys.exit(f"make_references.py: unknown reference(s) {sorted(unknown)}; "
                 f"valid: {[r[0] for r in REFERENCES]}")
    os.makedirs(OUT_DIR, exist_ok=True)
    meta_path = os.path.join(OUT_DIR, "references.json")
    meta = {}
    if os.path.exists(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)

    tmp = tempfile.mkdtemp(prefix="hf-refs-")
    try:
        for ref in REFERENCES:
            name, scene, scn_dir, integ, w, h, spp, seed = ref
            if only and name not in only:
                continue
            if args.spp:
                spp = args.spp
            out = os.path.join(OUT_DIR, name + ".exr")
            cmd = command(exe, ref, out, seed, spp)
            secs, _ = run_locked(cmd, args.dry_run)
            entry = {
                "scene": scene, "scn_dir": scn_dir, "integrator": integ, "width": w, "height": h,
                "spp": spp, "seed": seed, "seconds": round(secs, 1),
                "command": " ".join(["hydra-fourier"] + cmd[1:]).replace(OUT_DIR + "/", "tests/data/references/"),
            }
            if not args.no_noise and not args.dry_run:
                out2 = os.path.join(tmp, name + "_noise.exr")
                secs2, _ = run_locked(command(exe, ref, out2, seed + NOISE_SEED_OFFSET, spp), False)
                c = compare(exe, out, out2)
                entry["noise"] = {"second_seed": seed + NOISE_SEED_OFFSET, "seconds": round(secs2, 1),
                                  "mean_delta_e": c["mean_delta_e"], "max_delta_e": c["max_delta_e"],
                                  "psnr": c["psnr"], "rmse": c["rmse"]}
                print(f"  {name}: {secs:.1f} s; ref vs ref' mean dE {c['mean_delta_e']:.4f}, "
                      f"max dE {c['max_delta_e']:.3f}, PSNR {c['psnr']:.2f} dB", flush=True)
            elif not args.dry_run:
                old = meta.get(name, {})
                if old.get("spp") == spp and old.get("seed") == seed and "noise" in old:
                    entry["noise"] = old["noise"]
            if not args.dry_run:
                entry["bytes"] = os.path.getsize(out)
                meta[name] = entry
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if args.dry_run:
        return
    with open(meta_path, "w") as f:
        json.dump(meta, f, indent=2, sort_keys=True)
        f.write("\n")
    write_readme(meta)


def write_readme(meta):
    lines = [
        "# Regression references",
        "",
        "High-spp renders used by `tests/regression/test_regression.cpp` (tests_regression). Written by",
        "`/usr/bin/python3 scripts/make_references.py` with the project's own `hydra-fourier` CLI; do not edit by hand",
        "(this README and `references.json` are regenerated with the images). Documentation:",
        "docs/contributing.md.",
        "",
        "Noise: each reference was rendered a second time with seed + 1000 and compared with",
        "`hydra-fourier compare --json`; the columns give mean / max ΔE76 and PSNR between the two",
        "independent references (the noise of one reference against the converged image is about",
        "1/√2 of that difference in RMSE terms).",
        "",
        "| reference | integrator | size | spp | seed | time (s) | bytes | ref vs ref′ mean ΔE | max ΔE | PSNR (dB) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, e in meta.items():
        n = e.get("noise", {})
        fmt = lambda k, p: (f"{n[k]:.{p}f}" if n.get(k) is not None else "—")
        lines.append(f"| `{name}.exr` | {e['integrator']} | {e['width']}×{e['height']} | {e['spp']} | {e['seed']} | "
                     f"{e['seconds']} | {e['bytes']} | {fmt('mean_delta_e', 4)} | {fmt('max_delta_e', 3)} | "
                     f"{fmt('psnr', 2)} |")
    total = sum(e["seconds"] + e.get("noise", {}).get("seconds", 0) for e in meta.values())
    lines += ["", f"Total render time (references + noise renders, 2 cores, times from the CLI summary): "
              f"{total:.0f} s.", "",
              "Command lines (run from the repository root):", "", "```"]
    for name, e in meta.items():
        lines.append(e["command"])
    lines += ["```", ""]
    with open(os.path.join(OUT_DIR, "README.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
