#!/usr/bin/env python3
"""Builds the measured spectral texture of scenes/textures/ (docs/textures.md).

The 24 ColorChecker Classic reflectances (Ohta 1997, 5 nm) as a 6x4 chart, nearest-neighbour
upsampled to 256x192 texels, 5 nm bands 380..780 nm (81 bands), written as a multispectral OpenEXR
with float channels S0.380nm ... S0.780nm (ZIP): scenes/textures/colorchecker_5nm.exr, plus the
plane mesh of scenes/textures/spectral_chart.xml.

Debian 12 has no Python OpenEXR/numpy by default, so the pixels are written by the renderer's own
sub-command (hydra-fourier make-spectral-texture, tools/spectral_texture_command.cpp, OpenImageIO);
this script only drives it with the committed parameters.

    scripts/make_spectral_texture.py [--exe build/tools/hydra-fourier] [--bands-dir DIR]
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "tools", "hydra-fourier"))
    ap.add_argument("--bands-dir", default=None, help="also write per-band images band_<l>nm.exr here")
    a = ap.parse_args()
    out_dir = os.path.join(ROOT, "scenes", "textures")
    os.makedirs(os.path.join(out_dir, "meshes"), exist_ok=True)
    cmd = [a.exe, "make-spectral-texture",
           os.path.join(ROOT, "data", "spectra", "reflectances", "colorchecker_classic_ohta1997_5nm.csv"),
           "--out", os.path.join(out_dir, "colorchecker_5nm.exr"),
           "--size", "256x192", "--grid", "6x4", "--range", "380", "780",
           "--plane-mesh", os.path.join(out_dir, "meshes", "plane.vsgf")]
    if a.bands_dir:
        cmd += ["--bands-dir", a.bands_dir]
    print(" ".join(cmd))
    return subprocess.call(cmd)


if __name__ == "__main__":
    sys.exit(main())
