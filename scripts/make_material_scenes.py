#!/usr/bin/python3
"""Writes the material test scenes (committed outputs; rerun after editing this file):

  scenes/materials/fresnel_spheres_fl11.xml   four rough-conductor spheres (gold, copper, silver,
                                              aluminium; measured eta/k) on a diffuse floor, under a
                                              CIE FL11 (tri-band fluorescent, peaked) area lamp plus
                                              a dim FL11 sky
  scenes/materials/fresnel_spheres_a.xml      the same under CIE illuminant A (smooth)

  scenes/materials/neural_thin_film.xml       a soap bubble (transparent thin_film: air | soap film,
                                              eta 1.33, thickness map 100-600 nm | air) and a rough
                                              gold sphere, both with <fresnel type="neural"/> (the
                                              networks in scenes/materials/neural/, trained by
                                              hydra-fourier train-fresnel: docs/neural-fresnel.md),
                                              on a diffuse floor under CIE D65
  scenes/materials/textures/bubble_thickness.image4ub   its thickness map (t in [0, 1], linear)

Every conductor of the Fresnel scenes carries <fresnel type="exact"/>; bench/bench_fresnel.cpp
renders the scenes with each Fresnel choice by rewriting that attribute in memory (docs/materials.md).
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
    sc.rough_conductor(mid, name, eta_id, k_id, ALPHA, fresnel="exact")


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



def bubble_thickness_map(path, w=256, h=128):
    """The soap bubble's thickness texture (t in [0, 1] -> 100 + 500 t nm): thin at the top, thick at
    the bottom (a draining film), with slow swirls. u goes around the sphere, v from the top pole
    (0) to the bottom pole (1) (vsgf.MeshBuilder.add_uv_sphere). .image4ub: int32 width, height,
    then RGBA8 rows."""
    import numpy as np
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    U, V = np.meshgrid(u, v)
    t = 0.08 + 0.8 * V ** 1.4 + 0.07 * np.sin(2 * np.pi * (3 * U + 1.5 * V)) * np.sin(np.pi * V) \
        + 0.04 * np.sin(2 * np.pi * (7 * U - 2 * V))
    t = np.clip(t, 0.0, 1.0)
    g = np.round(t * 255).astype(np.uint8)
    rgba = np.stack([g, g, g, np.full_like(g, 255)], axis=-1)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(np.array([w, h], dtype="<i4").tobytes())
        f.write(rgba.tobytes())
    print(f"wrote {os.path.relpath(path, ms.ROOT)}")
    return 8 + w * h * 4, w, h


def make_neural_thin_film():
    d = os.path.join(ms.ROOT, "scenes", "materials")
    spd = os.path.join(d, "spd")
    ms.lamp_spd(os.path.join(spd, "cie_d65.spd"), "illuminants/cie_std_illum_D65_1nm.csv", "D65")
    size, tw, th = bubble_thickness_map(os.path.join(d, "textures", "bubble_thickness.image4ub"))
    floor = MeshBuilder()
    a = 6.0
    floor.add_quad((-a, 0, -a), (a, 0, -a), (a, 0, a), (-a, 0, a), (0, 1, 0), 0)
    bubble = MeshBuilder()
    bubble.add_uv_sphere((-1.05, 1.15, 0), 1.0, 96, 48, material=1)
    gold = MeshBuilder()
    gold.add_uv_sphere((1.25, 0.8, 0.2), 0.8, 64, 32, material=2)
    sc = ms.SceneXML("Neural Fresnel test: a soap bubble (thin_film, transparent: air | soap film eta 1.33, "
                     "thickness map 100-600 nm | air) and a rough gold sphere (rough_conductor, GGX alpha 0.2), "
                     "both with <fresnel type=\"neural\"/> (change it to type=\"exact\" for the exact models), "
                     "on a diffuse floor (0.5), lit by CIE D65: a square area lamp and a dim sky. "
                     "Written by scripts/make_material_scenes.py.")
    half = sc.spectrum("uniform05", "spd/uniform05.spd")
    sc.diffuse(0, "floor", half, val=1.0)
    sc.materials.append(
        '  <material id="1" name="bubble" type="thin_film">\n'
        '    <bsdf type="ggx" />\n'
        '    <alpha val="0" />\n'
        '    <transparent val="1" />\n'
        '    <eta val="1" />\n'
        '    <k val="0" />\n'
        '    <ext_ior val="1" />\n'
        '    <layers>\n'
        '      <layer>\n'
        '        <thickness val="300" />\n'
        '        <eta val="1.33" />\n'
        '      </layer>\n'
        '    </layers>\n'
        '    <thickness_map min="100" max="600">\n'
        '      <texture id="0" type="texref" input_gamma="1" addressing_mode_v="clamp" />\n'
        '    </thickness_map>\n'
        '    <fresnel type="neural" loc="neural/soap_film.hfnn" />\n'
        '  </material>')
    e = sc.spectrum("Au_eta", "spd/Au_eta.spd")
    k = sc.spectrum("Au_k", "spd/Au_k.spd")
    sc.materials.append(
        '  <material id="2" name="gold" type="rough_conductor">\n'
        '    <bsdf type="ggx" />\n'
        '    <alpha val="0.2" />\n'
        '    <fresnel type="neural" loc="neural/gold.hfnn" />\n'
        f'    <eta val="1">\n      <spectrum id="{e}" type="ref" />\n    </eta>\n'
        f'    <k val="1">\n      <spectrum id="{k}" type="ref" />\n    </k>\n'
        '  </material>')
    s = sc.spectrum("cie_d65", "spd/cie_d65.spd")
    sc.mesh("floor", "meshes/floor.vsgf", floor, d)
    sc.mesh("bubble", "meshes/bubble.vsgf", bubble, d)
    sc.mesh("gold_sphere", "meshes/gold_sphere.vsgf", gold, d)
    sc.rect_light("lamp", s, 12.0, (-1.0, 5.0, 2.5), 1.2)
    sc.sky_light("sky", s, 0.25)
    out = os.path.join(d, "neural_thin_film.xml")
    camera = ((0, 1.7, 6.8), (0.1, 1.0, 0), 36)
    sc.write(out, camera, 128, 96, spp=256, trace_depth=8, diff_depth=4)
    with open(out) as f:
        text = f.read().replace("Written by scripts/make_scenes.py", "Written by scripts/make_material_scenes.py")
    text = text.replace("<textures_lib>\n</textures_lib>",
                        "<textures_lib>\n"
                        f'  <texture id="0" name="bubble_thickness" loc="textures/bubble_thickness.image4ub" '
                        f'offset="8" bytesize="{size}" width="{tw}" height="{th}" />\n'
                        "</textures_lib>")
    with open(out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
    make_neural_thin_film()
