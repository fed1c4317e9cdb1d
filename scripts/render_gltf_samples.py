#!/usr/bin/python3
"""Renders Khronos glTF sample models with hydra-fourier and writes a contact sheet.

  /usr/bin/python3 scripts/render_gltf_samples.py [--models DIR ...] [--out out/gltf_samples]
                                         [--spp 16] [--size 256] [--integrator spectral]
                                         [--exe build/tools/hydra-fourier] [--list Box,Duck,...]

Each model NAME is looked up in every --models DIR (default: scenes/gltf_samples, the models this
repository vendors; add a checkout of KhronosGroup/glTF-Sample-Assets/Models or of
glTF-Sample-Models/2.0 for the rest) as DIR/NAME/glTF-Binary/NAME.glb, DIR/NAME/glTF/NAME.gltf,
DIR/NAME/glTF-Embedded/NAME.gltf or DIR/NAME/NAME.gltf|glb, in that order. Every model is rendered
at SIZE x SIZE (its camera's aspect ratio is overridden); the load time, render time and peak
memory come from the renderer's own summary. Output: OUT/<NAME>.png, OUT/results.csv,
OUT/results.json and OUT/contact_sheet.png (a missing model or a failed load is a grey tile saying
why).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_summary import loading_seconds, preparation_seconds, time_phases  # noqa: E402

DEFAULT_LIST = ["Box", "BoxTextured", "Duck", "Avocado", "DamagedHelmet", "FlightHelmet", "Sponza", "MetalRoughSpheres",
                "NormalTangentTest", "AlphaBlendModeTest", "TextureTransformTest", "Cameras", "LightsPunctualLamp",
                "TransmissionTest", "IORTestGrid"]


def find_model(name, dirs):
    for d in dirs:
        for rel in (f"{name}/glTF-Binary/{name}.glb", f"{name}/glTF/{name}.gltf", f"{name}/glTF-Embedded/{name}.gltf",
                    f"{name}/{name}.gltf", f"{name}/{name}.glb", f"{name}.gltf", f"{name}.glb"):
            p = os.path.join(d, rel)
            if os.path.isfile(p):
                return p
    return None


def render(exe, path, out_png, size, spp, integrator):
    cmd = [exe, "-in", path, "-out", out_png, "-width", str(size), "-height", str(size), "-spp", str(spp),
           "-integrator", integrator]
    p = subprocess.run(cmd, capture_output=True, text=True)
    r = {"status": "ok" if p.returncode == 0 else "error", "exit": p.returncode}
    t = time_phases(p.stdout)
    if t:
        r["render_s"], r["prepare_s"], r["load_s"] = t["render"], preparation_seconds(t), loading_seconds(t)
    m = re.search(r"peak memory\s+([\d.]+) MiB", p.stdout)
    if m:
        r["peak_mib"] = float(m.group(1))
    warnings = [l for l in p.stderr.splitlines() if "warning:" in l]
    r["warnings"] = len(warnings)
    r["warning_lines"] = warnings[:6]
    if p.returncode != 0:
        r["error"] = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
    return r


def contact_sheet(rows, out_dir, size):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
    import textwrap
    cols = 5
    n = len(rows)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(cols * 2.9, nrows * 3.5), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for i, r in enumerate(rows):
        ax = axes.flat[i]
        png = os.path.join(out_dir, r["model"] + ".png")
        if r["status"] == "ok" and os.path.isfile(png):
            ax.imshow(mpimg.imread(png))
            cap = f"{r['model']}\nload {r.get('load_s', 0):.2f} s  render {r.get('render_s', 0):.2f} s\n" \
                  f"{r.get('peak_mib', 0):.0f} MiB" + (f", {r['warnings']} warning(s)" if r.get("warnings") else "")
            ax.set_title(cap, fontsize=8)
        else:
            ax.imshow([[[0.35, 0.35, 0.35]]], extent=(0, size, 0, size))
            why = r.get("error", r["status"])
            ax.text(size / 2, size / 2, "\n".join(textwrap.wrap(why, 34)[:8]), ha="center", va="center", fontsize=6.5,
                    color="white")
            ax.set_title(r["model"] + "\n" + r["status"], fontsize=8)
    fig.suptitle("hydra-fourier: glTF sample models", fontsize=11)
    fig.tight_layout()
    out = os.path.join(out_dir, "contact_sheet.png")
    fig.savefig(out, dpi=110)
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--models", action="append", default=[])
    ap.add_argument("--out", default=os.path.join(root, "out", "gltf_samples"))
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--integrator", default="spectral")
    ap.add_argument("--exe", default=os.path.join(root, os.environ.get("HF_BUILD_DIR", "build"), "tools", "hydra-fourier"))
    ap.add_argument("--list", default=",".join(DEFAULT_LIST))
    a = ap.parse_args()
    dirs = []
    for d in a.models + [os.path.join(root, "scenes", "gltf_samples")]:
        if os.path.realpath(d) not in [os.path.realpath(x) for x in dirs]:
            dirs.append(d)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for name in [s for s in a.list.split(",") if s]:
        path = find_model(name, dirs)
        if not path:
            r = {"model": name, "status": "missing", "error": "not found in " + ", ".join(os.path.relpath(d, root) for d in dirs)}
        else:
            r = {"model": name, "path": os.path.relpath(path, root)}
            r.update(render(a.exe, path, os.path.join(a.out, name + ".png"), a.size, a.spp, a.integrator))
        rows.append(r)
        print(f"{name:22s} {r['status']:8s} " + (f"load {r.get('load_s', 0):6.2f} s  render {r.get('render_s', 0):6.2f} s  "
                                                 f"{r.get('peak_mib', 0):7.1f} MiB  warnings {r.get('warnings', 0)}"
                                                 if r["status"] == "ok" else r.get("error", "")), flush=True)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(a.out, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "status", "load_s", "render_s", "peak_mib", "warnings", "path", "error"])
        for r in rows:
            w.writerow([r["model"], r["status"], r.get("load_s", ""), r.get("render_s", ""), r.get("peak_mib", ""),
                        r.get("warnings", ""), r.get("path", ""), r.get("error", "")])
    print("contact sheet:", contact_sheet(rows, a.out, a.size))
    ok = sum(r["status"] == "ok" for r in rows)
    print(f"{ok} of {len(rows)} rendered")


if __name__ == "__main__":
    sys.exit(main())
