#!/usr/bin/env python3
"""Renders every scene in scenes/ small in each integrator and compares the images bit for bit
(`compare --exact`) with reference images kept in tests/data/identical_images/.

It guards changes that must not change what the renderer computes (a restructuring, a new file
layout, a faster data structure): any difference in any channel of any image fails. A change that
is meant to change images regenerates the references with --update and says so in its message.

The renders force the baseline coefficient kernels (HF_SIMD=sse2) and a fixed seed, so the images
depend on the code and the compiler, not on the CPU's vector width or the number of threads.

usage: check_identical_images.py --bin BUILD/tools/hydra-fourier [--update [--rewrite-all]] [--work DIR]
                                 [--scenes DIR] [--reference DIR] [--integrators a,b,...]
exit status: 0 all identical (or updated), 1 a difference or a failed render, 2 usage error.
"""
import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
INTEGRATORS = ["rgb", "spectral", "spec32", "fourier", "spectral_cv"]
SIZE, SPP, SEED = 16, 2, 1
# Scenes whose relative paths start from another folder than their own (-scn_dir), as HydraCore3's.
SCENE_DIRS = {"hydracore3/test_spectral/spectral_cornell_conductor.xml": "hydracore3"}


def scene_files(scenes_dir):
    files = []
    for p in sorted(scenes_dir.rglob("*")):
        if p.suffix in (".xml", ".gltf", ".glb") and p.is_file():
            # Hydra XML scenes only: a settings sidecar or a library file has no <scenes>/<scene>.
            if p.suffix == ".xml" and b"<scenes" not in p.read_bytes()[:1 << 20]:
                continue
            files.append(p)
    return files


def image_name(scene, scenes_dir, integrator):
    rel = scene.relative_to(scenes_dir).with_suffix("")
    return "__".join(rel.parts) + "__" + integrator + ".exr"


def render(binary, scene, scenes_dir, integrator, out):
    env = dict(os.environ, HF_SIMD="sse2")
    cmd = [binary, "-in", str(scene), "-integrator", integrator, "-width", str(SIZE), "-height",
           str(SIZE), "-spp", str(SPP), "--seed", str(SEED), "--quiet", "-out", str(out)]
    base = SCENE_DIRS.get(scene.relative_to(scenes_dir).as_posix())
    if base:
        cmd += ["-scn_dir", str(scenes_dir / base)]
    # Inside the repository the scene is named relative to its root (the image header records the
    # scene path as given: no path of the machine that made a reference ends up in it).
    try:
        rel = scene.relative_to(ROOT)
        cmd[cmd.index(str(scene))] = str(rel)
        if base:
            cmd[-1] = str((scenes_dir / base).relative_to(ROOT))
        cwd = ROOT
    except ValueError:
        cwd = None
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=cwd)
    return r.returncode, r.stderr.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="the hydra-fourier executable")
    ap.add_argument("--scenes", default=str(ROOT / "scenes"))
    ap.add_argument("--reference", default=str(ROOT / "tests" / "data" / "identical_images"))
    ap.add_argument("--integrators", default=",".join(INTEGRATORS))
    ap.add_argument("--work", help="folder for the new renders (default: a temporary folder, removed)")
    ap.add_argument("--update", action="store_true", help="write the renders whose pixels changed as the new references")
    ap.add_argument("--rewrite-all", action="store_true", help="with --update: rewrite every reference (e.g. for a header change)")
    a = ap.parse_args()

    binary = str(pathlib.Path(a.bin).resolve())
    scenes_dir = pathlib.Path(a.scenes).resolve()
    ref_dir = pathlib.Path(a.reference)
    integrators = [s for s in a.integrators.split(",") if s]
    scenes = scene_files(scenes_dir)
    if not scenes:
        print(f"no scenes under {scenes_dir}", file=sys.stderr)
        return 2
    work = pathlib.Path(a.work) if a.work else pathlib.Path(tempfile.mkdtemp(prefix="hf-identical-"))
    work.mkdir(parents=True, exist_ok=True)
    if a.update:
        ref_dir.mkdir(parents=True, exist_ok=True)

    failures, same, written, expected = [], 0, 0, set()
    for scene in scenes:
        for integ in integrators:
            name = image_name(scene, scenes_dir, integ)
            expected.add(name)
            out = work / name
            rc, err = render(binary, scene, scenes_dir, integ, out)
            if rc != 0:
                failures.append(f"{name}: render failed (exit {rc}): {err.splitlines()[-1] if err else ''}")
                continue
            if a.update:
                # Only images whose pixels changed are rewritten (a header holds the time of writing).
                ref = ref_dir / name
                if ref.exists() and subprocess.run([binary, "compare", str(ref), str(out), "--exact"],
                                                   capture_output=True).returncode == 0 and not a.rewrite_all:
                    continue
                shutil.copyfile(out, ref)
                written += 1
                continue
            ref = ref_dir / name
            if not ref.exists():
                failures.append(f"{name}: no reference image (run with --update to make one)")
                continue
            c = subprocess.run([binary, "compare", str(ref), str(out), "--exact"], capture_output=True, text=True)
            if c.returncode != 0:
                first = (c.stdout + c.stderr).strip().splitlines()
                failures.append(f"{name}: differs from the reference: {first[0] if first else ''}")
            else:
                same += 1
    if a.update:
        stale = [p for p in ref_dir.glob("*.exr") if p.name not in expected]
        for p in stale:
            p.unlink()
        print(f"wrote {written} reference images to {ref_dir}"
              + (f", removed {len(stale)} stale" if stale else ""))
    else:
        extra = sorted(p.name for p in ref_dir.glob("*.exr") if p.name not in expected)
        for n in extra:
            failures.append(f"{n}: a reference image with no scene (a scene was renamed or removed?)")
        print(f"{same} of {len(expected)} images identical to the references "
              f"({len(scenes)} scenes x {len(integrators)} integrators, {SIZE}x{SIZE}, {SPP} spp)")
    for f in failures:
        print("  " + f)
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
