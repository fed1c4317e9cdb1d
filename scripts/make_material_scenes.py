#!/usr/bin/python3
"""Writes the material test scenes (committed outputs; rerun after editing this file):

  scenes/materials/fresnel_spheres_fl11.xml   four rough-conductor spheres (gold, copper, silver,
                                              aluminium; measured eta/k) on a diffuse floor, under a
                                              CIE FL11 (tri-band fluorescent, peaked) area lamp plus
                                              a dim FL11 sky
  scenes/materials/fresnel_spheres_a.xml      the same under CIE illuminant A (smooth)

Every conductor carries <fresnel type="exact"/>; bench/bench_fresnel.cpp renders the scenes with
each Fresnel choice by rewriting that attribute in memory (docs/FRESNEL.md).
Uses the helpers of scripts/make_scenes.py (SceneXML, lamp_spd, write_spd) and scripts/vsgf.py.
Usage: /usr/bin/python3 scripts/make_material_scenes.py   (Python 3 + numpy)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_scenes as ms  # noqa: E402
from vsgf import MeshBuilder  # noqa: E402

METALS = [("gold", "Au"), ("copper", "Cu"), ("silver", "Ag"), ("aluminium", "Al")]
ALPHA = 0.15


def conductor(sc, mid, name, eta_id, k_id):
    sc.materials.append(
        f'  <material id="{mid}" name="{name}" type="rough_conductor">\n'
        f'    <bsdf type="ggx" />\n'
        f'    <alpha val="{ALPHA:g}" />\n'
        f'    <fresnel type="exact" />\n'
        f'    <eta val="1">\n'
        f'      <spectrum id="{eta_id}" type="ref" />\n'
        f'    </eta>\n'
        f'    <k val="1">\n'
        f'      <spectrum id="{k_id}" type="ref" />\n'
        f'    </k>\n'
        f'  </material>')


def main():
    d = os.path.join(ms.ROOT, "scenes", "materials")
    spd = os.path.join(d, "spd")
    for _, sym in METALS:
        rel = f"ior/metal_{sym}_eta_k.csv"
        for col in ("eta", "k"):
            lam, val = ms.read_csv_column(rel, col)
            ms.write_spd(os.path.join(spd, f"{sym}_{col}.spd"), lam, val,
                         [f"source: data/spectra/{rel}, column '{col}' (unscaled)"])
    ms.lamp_spd(os.path.join(spd, "cie_fl11.spd"), "illuminants/cie_illum_FL_1nm.csv", "FL11")
    ms.lamp_spd(os.path.join(spd, "cie_a.spd"), "illuminants/cie_std_illum_A_1nm.csv", "A")
    ms.flat_spd(os.path.join(spd, "uniform05.spd"), 0.5, "floor reflectance")

    floor = MeshBuilder()
    a = 6.0
    floor.add_quad((-a, 0, -a), (a, 0, -a), (a, 0, a), (-a, 0, a), (0, 1, 0), 0)
    spheres = MeshBuilder()
    for i in range(len(METALS)):
        spheres.add_uv_sphere((-2.7 + 1.8 * i, 0.8, 0), 0.8, 64, 32, material=1 + i)
    camera = ((0, 2.2, 7.5), (0, 0.7, 0), 36)
    for lamp, lamp_name, desc in (("cie_fl11", "fl11", "CIE FL11 (tri-band fluorescent, narrow peaks)"),
                                  ("cie_a", "a", "CIE illuminant A (incandescent, smooth)")):
        sc = ms.SceneXML(f"Fresnel test: rough conductors (GGX alpha {ALPHA:g}) gold, copper, silver, aluminium "
                         f"(eta/k from data/spectra/ior) on a diffuse floor (0.5), lit by {desc}: a square area lamp "
                         "above and a dim sky of the same spectrum. Written by scripts/make_material_scenes.py.")
        half = sc.spectrum("uniform05", "spd/uniform05.spd")
        sc.diffuse(0, "floor", half, val=1.0)
        for i, (name, sym) in enumerate(METALS):
            e = sc.spectrum(f"{sym}_eta", f"spd/{sym}_eta.spd")
            k = sc.spectrum(f"{sym}_k", f"spd/{sym}_k.spd")
            conductor(sc, 1 + i, name, e, k)
        s = sc.spectrum(lamp, f"spd/{lamp}.spd")
        sc.mesh("floor", "meshes/floor.vsgf", floor, d)
        sc.mesh("spheres", "meshes/spheres.vsgf", spheres, d)
        sc.rect_light("lamp", s, 12.0, (-1.0, 5.0, 2.0), 1.2)
        sc.sky_light("sky", s, 0.15)
        out = os.path.join(d, f"fresnel_spheres_{lamp_name}.xml")
        sc.write(out, camera, 96, 96, spp=64, trace_depth=6, diff_depth=6)
        with open(out) as f:  # SceneXML's header names make_scenes.py; these come from this script
            text = f.read().replace("Written by scripts/make_scenes.py", "Written by scripts/make_material_scenes.py")
        with open(out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
