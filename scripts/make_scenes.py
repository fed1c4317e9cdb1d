#!/usr/bin/python3
"""Writes the project's own Hydra scenes (committed outputs; rerun after editing this file):

  scenes/cornell/cornell.xml            the default demo scene (embedded in the executable): a spectral
                                        Cornell box, measured wall reflectances, two white boxes, one
                                        rectangular CIE D65 area light
  scenes/fourier/scene1_lamps.xml       the same box lit by three real lamps of different spectra
                                        (CIE FL11 tri-band fluorescent, CIE LED-B3, CIE illuminant A)
  scenes/fourier/scene2_peaks.xml       the same box with ColorChecker reflectances, lit by CIE FL12
                                        at 1 nm (sharp mercury / rare-earth lines)
  scenes/fourier/scene3_fl10_rgb_led.xml other ColorChecker patches and a rough gold sphere under CIE FL10
                                        and a CIE LED-RGB1 lamp (both peaked)
  scenes/fourier/furnace.xml            a reflectance-1 diffuse sphere in a constant sky of radiance 1
  scenes/fourier/point_in_sphere.xml    an omni point light at the centre of a diffuse sphere, the camera
                                        inside (closed form, see the comment in the file)
  scenes/fourier/lines_lamp.xml         the Cornell box lit by a lamp of three narrow Gaussian emission lines
                                        (sigma 1.5 nm at 450, 545, 611 nm): MESE on line spectra
  scenes/fourier/a_colorchecker.xml     ColorChecker box (as scene 2) under CIE illuminant A (smooth lamp)
  scenes/fourier/led_colorchecker.xml   the same under CIE LED-B3 (phosphor LED, smooth)
  scenes/fourier/chart_texture.xml      a diffuse quad textured with a saturated 4x4 colour-chart PNG under a
                                        white (D65-shaped RGB) sky: automatic M with textures
  scenes/fourier/dispersive_caustics.xml  an SF11 flint-glass sphere on a white floor under a small lamp:
                                        dispersive caustics (hero-wavelength collapse)

Only "diffuse" materials (and scene 3's "rough_conductor"), "area"/"rect", "sky" and "point" lights are used, so the scenes render as soon
as the core does. Light spectra are written to <scene>/spd/*.spd with a comment naming the source file
and column; lamp spectra are scaled to luminance 1 (sum S*ybar / sum ybar = 1, CIE 1931 2 deg), so a
light's radiance is set by its <multiplier>.

Usage: /usr/bin/python3 scripts/make_scenes.py   (Python 3 + numpy)
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vsgf import MeshBuilder  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SPECTRA = os.path.join(ROOT, "data", "spectra")

# ---------------------------------------------------------------------------------------------
# Spectra


def read_csv_column(rel, column):
    """(wavelengths, values) of one column of a data/spectra CSV file (first column: wavelength)."""
    path = os.path.join(SPECTRA, rel)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    if column not in header:
        raise SystemExit(f"{path}: no column '{column}'; columns are {header[1:]}")
    c = header.index(column)
    lam = np.array([float(r[0]) for r in rows[1:] if r and r[c] != ""])
    val = np.array([float(r[c]) for r in rows[1:] if r and r[c] != ""])
    return lam, val


_YBAR = None


def luminance(lam, val):
    """sum S*ybar / sum ybar on a 1 nm grid over 360..830 nm (0 outside the data)."""
    global _YBAR
    if _YBAR is None:
        _YBAR = read_csv_column("cmf/cie1931_2deg_xyz_1nm.csv", "ybar")
    yl, yv = _YBAR
    grid = np.arange(360.0, 831.0)
    y = np.interp(grid, yl, yv, left=0, right=0)
    s = np.interp(grid, lam, val, left=0, right=0)
    return float((s * y).sum() / y.sum())


def write_spd(path, lam, val, comments):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        for c in comments:
            f.write(f"# {c}\n")
        for l, v in zip(lam, val):
            f.write(f"{l:g} {v:.6g}\n")


def lamp_spd(path, rel, column, lo=360, hi=830):
    lam, val = read_csv_column(rel, column)
    keep = (lam >= lo) & (lam <= hi)
    lam, val = lam[keep], val[keep]
    y = luminance(lam, val)
    write_spd(path, lam, val / y, [f"source: data/spectra/{rel}, column '{column}'",
                                   f"scaled by 1/{y:.6g} to luminance 1 (sum S*ybar / sum ybar, CIE 1931 2 deg, 360-830 nm)"])


def reflectance_spd(path, rel, column):
    lam, val = read_csv_column(rel, column)
    write_spd(path, lam, val, [f"source: data/spectra/{rel}, column '{column}' (reflectance, unscaled)"])


def copy_cornell_spd(path, name):
    """HydraCore3's cornell_*.spd (400-700 nm, 4 nm), extended with the edge values to 360 / 830 nm
    so that the walls do not turn black outside 400-700 nm."""
    src = os.path.join(ROOT, "scenes", "hydracore3", "data", "spd", f"cornell_{name}.spd")
    d = np.loadtxt(src, comments="#")
    lam = np.concatenate([[360.0], d[:, 0], [830.0]])
    val = np.concatenate([[d[0, 1]], d[:, 1], [d[-1, 1]]])
    write_spd(path, lam, val, [f"source: scenes/hydracore3/data/spd/cornell_{name}.spd (HydraCore3, MIT), "
                               "extended with its edge values to 360 and 830 nm"])


def flat_spd(path, value, what):
    write_spd(path, [360.0, 830.0], [value, value], [f"constant {value:g} ({what})"])


# ---------------------------------------------------------------------------------------------
# Geometry. The box is HydraCore3's Cornell box: walls at +-4, open towards +z, camera at z = 14.
# Material ids are per surface so that every scene can give each surface its own spectrum:
FLOOR, CEILING, BACK, LEFT, RIGHT, SHORT_BOX, TALL_BOX, SPHERE = range(8)
SURFACES = ["floor", "ceiling", "back_wall", "left_wall", "right_wall", "short_box", "tall_box", "sphere"]


def room_mesh():
    m = MeshBuilder()
    a = 4.0
    m.add_quad((-a, -a, -a), (a, -a, -a), (a, -a, a), (-a, -a, a), (0, 1, 0), FLOOR)
    m.add_quad((-a, a, -a), (a, a, -a), (a, a, a), (-a, a, a), (0, -1, 0), CEILING)
    m.add_quad((-a, -a, -a), (a, -a, -a), (a, a, -a), (-a, a, -a), (0, 0, 1), BACK)
    m.add_quad((-a, -a, -a), (-a, a, -a), (-a, a, a), (-a, -a, a), (1, 0, 0), LEFT)
    m.add_quad((a, -a, -a), (a, a, -a), (a, a, a), (a, -a, a), (-1, 0, 0), RIGHT)
    return m


def boxes_mesh(with_sphere=False):
    m = MeshBuilder()
    m.add_box(center=(1.4, -4 + 1.2, 1.1), size=(2.4, 2.4, 2.4), angle_deg=-17, materials=SHORT_BOX)
    m.add_box(center=(-1.4, -4 + 2.4, -1.3), size=(2.4, 4.8, 2.4), angle_deg=20, materials=TALL_BOX)
    if with_sphere:
        m.add_uv_sphere(center=(1.4, -4 + 2.4 + 0.9, 1.1), radius=0.9, n_phi=48, n_theta=24, material=SPHERE)
    return m


# ---------------------------------------------------------------------------------------------
# XML


def fmt_matrix(M):
    return " ".join(f"{v:g}" for v in np.asarray(M, float).reshape(-1))


def translate_scale(t, s=(1, 1, 1)):
    M = np.diag([s[0], s[1], s[2], 1.0])
    M[:3, 3] = t
    return M


class SceneXML:
    def __init__(self, comment):
        self.comment = comment
        self.spectra, self.materials, self.meshes, self.lights = [], [], [], []
        self.instances, self.light_instances = [], []
        self.textures = []

    def spectrum(self, name, loc):
        self.spectra.append(f'  <spectrum id="{len(self.spectra)}" name="{name}" loc="{loc}" />')
        return len(self.spectra) - 1

    def diffuse(self, mid, name, spectrum_id, val=1.0):
        self.materials.append(
            f'  <material id="{mid}" name="{name}" type="diffuse">\n'
            f'    <bsdf type="lambert" />\n'
            f'    <reflectance val="{val:g}">\n'
            f'      <spectrum id="{spectrum_id}" type="ref" />\n'
            f'    </reflectance>\n'
            f'  </material>')

    def rough_conductor(self, mid, name, eta_id, k_id, alpha, fresnel=None):
        """A GGX conductor with tabulated eta and k; fresnel: a <fresnel type> (None: the default)."""
        fresnel_line = f'    <fresnel type="{fresnel}" />\n' if fresnel else ''
        self.materials.append(
            f'  <material id="{mid}" name="{name}" type="rough_conductor">\n'
            f'    <bsdf type="ggx" />\n'
            f'    <alpha val="{alpha:g}" />\n'
            f'{fresnel_line}'
            f'    <eta val="1">\n'
            f'      <spectrum id="{eta_id}" type="ref" />\n'
            f'    </eta>\n'
            f'    <k val="1">\n'
            f'      <spectrum id="{k_id}" type="ref" />\n'
            f'    </k>\n'
            f'  </material>')

    def mesh(self, name, loc, builder, out_dir):
        path = os.path.join(out_dir, loc)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        size = builder.write(path)
        mid = len(self.meshes)
        V, T = len(builder.P), builder.triangle_count()
        self.meshes.append(f'  <mesh id="{mid}" name="{name}" type="vsgf" bytesize="{size}" loc="{loc}" '
                           f'offset="0" vertNum="{V}" triNum="{T}" />')
        self.instances.append(f'    <instance id="{len(self.instances)}" mesh_id="{mid}" rmap_id="-1" '
                              f'matrix="{fmt_matrix(np.eye(4))}" />')
        return mid

    def _intensity(self, spectrum_id, multiplier):
        return (f'    <intensity>\n'
                f'      <color val="1 1 1">\n'
                f'        <spectrum id="{spectrum_id}" type="ref" />\n'
                f'      </color>\n'
                f'      <multiplier val="{multiplier:g}" />\n'
                f'    </intensity>\n')

    def rect_light(self, name, spectrum_id, multiplier, center, half):
        """A square light in the plane y = center.y facing down (-y), half size `half`. The light's
        own rectangle is its visible and sampled shape (no separate mesh)."""
        lid = len(self.lights)
        self.lights.append(f'  <light id="{lid}" name="{name}" type="area" shape="rect" distribution="diffuse" visible="1">\n'
                           f'    <size half_length="{half:g}" half_width="{half:g}" />\n'
                           + self._intensity(spectrum_id, multiplier) + '  </light>')
        self.light_instances.append(f'    <instance_light id="{len(self.light_instances)}" light_id="{lid}" '
                                    f'matrix="{fmt_matrix(translate_scale(center))}" lgroup_id="-1" />')

    def sky_light(self, name, spectrum_id, multiplier):
        lid = len(self.lights)
        self.lights.append(f'  <light id="{lid}" name="{name}" type="sky" shape="point" distribution="uniform" visible="1">\n'
                           + self._intensity(spectrum_id, multiplier) + '  </light>')
        self.light_instances.append(f'    <instance_light id="{len(self.light_instances)}" light_id="{lid}" '
                                    f'matrix="{fmt_matrix(np.eye(4))}" lgroup_id="-1" />')

    def point_light(self, name, spectrum_id, multiplier, position):
        lid = len(self.lights)
        self.lights.append(f'  <light id="{lid}" name="{name}" type="point" shape="point" distribution="omni" visible="1">\n'
                           + self._intensity(spectrum_id, multiplier) + '  </light>')
        self.light_instances.append(f'    <instance_light id="{len(self.light_instances)}" light_id="{lid}" '
                                    f'matrix="{fmt_matrix(translate_scale(position))}" lgroup_id="-1" />')

    def write(self, path, camera, width, height, spp, trace_depth=6, diff_depth=6, integrator="spectral"):
        pos, look, fov = camera
        out = ['<?xml version="1.0"?>', f"<!-- {self.comment} -->",
               "<!-- Written by scripts/make_scenes.py; edit that script, not this file. -->",
               "<textures_lib>", *self.textures, "</textures_lib>",
               "<spectra_lib>", *self.spectra, "</spectra_lib>",
               "<materials_lib>", *self.materials, "</materials_lib>",
               "<geometry_lib>", *self.meshes, "</geometry_lib>",
               "<lights_lib>", *self.lights, "</lights_lib>",
               "<cam_lib>",
               '  <camera id="0" name="camera" type="uvn">',
               f"    <fov>{fov:g}</fov>",
               "    <nearClipPlane>0.01</nearClipPlane>",
               "    <farClipPlane>100.0</farClipPlane>",
               f"    <position>{pos[0]:g} {pos[1]:g} {pos[2]:g}</position>",
               f"    <look_at>{look[0]:g} {look[1]:g} {look[2]:g}</look_at>",
               "    <up>0 1 0</up>",
               "  </camera>",
               "</cam_lib>",
               "<render_lib>",
               '  <render_settings type="HydraModern" id="0">',
               f"    <width>{width}</width>",
               f"    <height>{height}</height>",
               f"    <trace_depth>{trace_depth}</trace_depth>",
               f"    <diff_trace_depth>{diff_depth}</diff_trace_depth>",
               f"    <maxRaysPerPixel>{spp}</maxRaysPerPixel>",
               f'    <integrator type="{integrator}" />',
               "  </render_settings>",
               "</render_lib>",
               "<scenes>",
               '  <scene id="0" name="scene" discard="1">',
               *self.instances, *self.light_instances,
               "  </scene>",
               "</scenes>", ""]
        with open(path, "w") as f:
            f.write("\n".join(out))
        print(f"wrote {os.path.relpath(path, ROOT)}")


CORNELL_CAMERA = ((0, 0, 14), (0, 0, 0), 45)


def cornell_materials(sc, spd_prefix):
    white = sc.spectrum("cornell_white", f"{spd_prefix}/cornell_white.spd")
    red = sc.spectrum("cornell_red", f"{spd_prefix}/cornell_red.spd")
    green = sc.spectrum("cornell_green", f"{spd_prefix}/cornell_green.spd")
    for mid, spec in [(FLOOR, white), (CEILING, white), (BACK, white), (LEFT, red), (RIGHT, green),
                      (SHORT_BOX, white), (TALL_BOX, white)]:
        sc.diffuse(mid, SURFACES[mid], spec)


def make_cornell():
    d = os.path.join(ROOT, "scenes", "cornell")
    for n in ("white", "red", "green"):
        copy_cornell_spd(os.path.join(d, "spd", f"cornell_{n}.spd"), n)
    lamp_spd(os.path.join(d, "spd", "cie_d65.spd"), "illuminants/cie_std_illum_D65_1nm.csv", "D65")
    sc = SceneXML("Spectral Cornell box: measured wall reflectances, two white boxes, a CIE D65 area light "
                  "(the default scene of hydra-fourier)")
    cornell_materials(sc, "spd")
    d65 = sc.spectrum("cie_d65", "spd/cie_d65.spd")
    sc.mesh("room", "meshes/room.vsgf", room_mesh(), d)
    sc.mesh("boxes", "meshes/boxes.vsgf", boxes_mesh(), d)
    sc.rect_light("ceiling_lamp", d65, 16.0, (0, 3.95, 0), 1.0)
    sc.write(os.path.join(d, "cornell.xml"), CORNELL_CAMERA, 256, 256, spp=64, trace_depth=6, diff_depth=6)
    return d


def make_fourier():
    d = os.path.join(ROOT, "scenes", "fourier")
    spd = os.path.join(d, "spd")
    for n in ("white", "red", "green"):
        copy_cornell_spd(os.path.join(spd, f"cornell_{n}.spd"), n)
    lamp_spd(os.path.join(spd, "cie_fl11.spd"), "illuminants/cie_illum_FL_1nm.csv", "FL11")
    lamp_spd(os.path.join(spd, "cie_fl12.spd"), "illuminants/cie_illum_FL_1nm.csv", "FL12")
    lamp_spd(os.path.join(spd, "cie_led_b3.spd"), "illuminants/cie_illum_LED_1nm.csv", "LED-B3")
    lamp_spd(os.path.join(spd, "cie_a.spd"), "illuminants/cie_std_illum_A_1nm.csv", "A")
    cc = {FLOOR: "white 9.5 (.05 D)", CEILING: "white 9.5 (.05 D)", BACK: "neutral 8 (.23 D)",
          LEFT: "red", RIGHT: "green", SHORT_BOX: "yellow", TALL_BOX: "blue", SPHERE: "magenta"}
    cc_files = {}
    for mid, col in cc.items():
        fn = "colorchecker_" + col.split(" (")[0].replace(" ", "_").replace(".", "_") + ".spd"
        reflectance_spd(os.path.join(spd, fn), "reflectances/colorchecker_classic_ohta1997_5nm.csv", col)
        cc_files[mid] = fn
    flat_spd(os.path.join(spd, "uniform1.spd"), 1.0, "furnace sky / white reflectance / point light")
    flat_spd(os.path.join(spd, "uniform05.spd"), 0.5, "reflectance 0.5")
    room, boxes = room_mesh(), boxes_mesh()

    # Scene 1: three lamps of different spectra side by side on the ceiling.
    sc = SceneXML("Fourier measurement scene 1: the Cornell box lit by three real lamps - CIE FL11 (tri-band "
                  "fluorescent), CIE LED-B3 (phosphor LED), CIE A (incandescent); each lamp luminance 1 x multiplier")
    cornell_materials(sc, "spd")
    s_fl, s_led, s_a = (sc.spectrum(n, f"spd/{n}.spd") for n in ("cie_fl11", "cie_led_b3", "cie_a"))
    sc.mesh("room", "meshes/room.vsgf", room, d)
    sc.mesh("boxes", "meshes/boxes.vsgf", boxes, d)
    for name, s, x in (("lamp_fl11", s_fl, -2.4), ("lamp_led_b3", s_led, 0.0), ("lamp_a", s_a, 2.4)):
        sc.rect_light(name, s, 16.0, (x, 3.95, 0), 0.6)
    sc.write(os.path.join(d, "scene1_lamps.xml"), CORNELL_CAMERA, 256, 256, spp=64)

    # Scene 2: ColorChecker surfaces under a sharply peaked fluorescent lamp (1 nm data).
    sc = SceneXML("Fourier measurement scene 2: ColorChecker reflectances (Ohta 1997) on every surface and a "
                  "sphere, lit by CIE FL12 at 1 nm (narrow emission lines)")
    ids = {}
    for mid, fn in cc_files.items():
        if fn not in ids:
            ids[fn] = sc.spectrum(fn[:-4], f"spd/{fn}")
        sc.diffuse(mid, SURFACES[mid], ids[fn])
    s_fl12 = sc.spectrum("cie_fl12", "spd/cie_fl12.spd")
    sc.mesh("room", "meshes/room.vsgf", room, d)
    sc.mesh("boxes_sphere", "meshes/boxes_sphere.vsgf", boxes_mesh(with_sphere=True), d)
    sc.rect_light("lamp_fl12", s_fl12, 16.0, (0, 3.95, 0), 1.0)
    sc.write(os.path.join(d, "scene2_peaks.xml"), CORNELL_CAMERA, 256, 256, spp=64)

    # Scene 3: other ColorChecker patches and a rough gold sphere under two peaked lamps: CIE FL10
    # (narrow tri-band fluorescent, 1 nm) and a smaller CIE LED-RGB1 (three narrow LED bands).
    lamp_spd(os.path.join(spd, "cie_fl10.spd"), "illuminants/cie_illum_FL_1nm.csv", "FL10")
    lamp_spd(os.path.join(spd, "cie_led_rgb1.spd"), "illuminants/cie_illum_LED_1nm.csv", "LED-RGB1")
    for col in ("eta", "k"):
        lam, val = read_csv_column("ior/metal_Au_eta_k.csv", col)
        write_spd(os.path.join(spd, f"Au_{col}.spd"), lam, val,
                  [f"source: data/spectra/ior/metal_Au_eta_k.csv, column '{col}' (unscaled)"])
    cc3 = {FLOOR: "white 9.5 (.05 D)", CEILING: "white 9.5 (.05 D)", BACK: "neutral 6.5 (.44 D)",
           LEFT: "purplish blue", RIGHT: "orange yellow", SHORT_BOX: "cyan", TALL_BOX: "foliage"}
    sc = SceneXML("Fourier measurement scene 3: other ColorChecker reflectances (Ohta 1997) and a rough gold "
                  "sphere (GGX alpha 0.2, measured eta/k), lit by CIE FL10 at 1 nm (narrow tri-band) and a "
                  "smaller CIE LED-RGB1 lamp (three narrow LED bands)")
    ids = {}
    for mid, col in cc3.items():
        fn = "colorchecker_" + col.split(" (")[0].replace(" ", "_").replace(".", "_") + ".spd"
        if fn not in ids:
            reflectance_spd(os.path.join(spd, fn), "reflectances/colorchecker_classic_ohta1997_5nm.csv", col)
            ids[fn] = sc.spectrum(fn[:-4], f"spd/{fn}")
        sc.diffuse(mid, SURFACES[mid], ids[fn])
    au_eta, au_k = sc.spectrum("Au_eta", "spd/Au_eta.spd"), sc.spectrum("Au_k", "spd/Au_k.spd")
    sc.rough_conductor(SPHERE, "gold_sphere", au_eta, au_k, alpha=0.2)
    s_fl10 = sc.spectrum("cie_fl10", "spd/cie_fl10.spd")
    s_rgb = sc.spectrum("cie_led_rgb1", "spd/cie_led_rgb1.spd")
    sc.mesh("room", "meshes/room.vsgf", room, d)
    sc.mesh("boxes_sphere", "meshes/boxes_sphere.vsgf", boxes_mesh(with_sphere=True), d)
    sc.rect_light("lamp_fl10", s_fl10, 16.0, (-0.8, 3.95, 0.3), 0.9)
    sc.rect_light("lamp_led_rgb1", s_rgb, 24.0, (2.2, 3.95, -1.5), 0.4)
    sc.write(os.path.join(d, "scene3_fl10_rgb_led.xml"), CORNELL_CAMERA, 256, 256, spp=64)

    # Furnace: a reflectance-1 sphere in a constant sky of radiance 1 -> every pixel has radiance 1
    # (the sphere is convex: a reflected ray always escapes to the sky after one bounce).
    sc = SceneXML("Furnace test: a diffuse sphere of reflectance 1 (radius 1) in a constant sky of radiance 1 "
                  "(flat spectrum). Expected: radiance 1 at every pixel and every wavelength.")
    one = sc.spectrum("uniform1", "spd/uniform1.spd")
    sc.diffuse(0, "white1", one, val=1.0)
    m = MeshBuilder()
    m.add_uv_sphere((0, 0, 0), 1.0, 96, 48, material=0)
    sc.mesh("sphere", "meshes/sphere_r1.vsgf", m, d)
    sc.sky_light("sky", one, 1.0)
    sc.write(os.path.join(d, "furnace.xml"), ((0, 0, 4), (0, 0, 0), 45), 256, 256, spp=64,
             trace_depth=8, diff_depth=8)

    # Point light at the centre of a sphere seen from inside.
    r, rho, intensity = 2.0, 0.5, 4.0
    L = (rho / np.pi) * (intensity / r ** 2) / (1 - rho)
    sc = SceneXML(f"Analytic test: an omni point light of radiant intensity I = {intensity:g} (flat spectrum 1 x "
                  f"multiplier {intensity:g}) at the centre of a diffuse sphere of radius r = {r:g}, reflectance "
                  f"rho = {rho:g} (flat), inward normals, camera inside. Direct radiance on the wall "
                  f"(rho/pi) I/r^2 = {(rho / np.pi) * intensity / r ** 2:.6g}; with all bounces "
                  f"L = (rho/pi)(I/r^2)/(1-rho) = {L:.6g} (trace_depth 32: truncation error rho^32)")
    half = sc.spectrum("uniform05", "spd/uniform05.spd")
    one = sc.spectrum("uniform1", "spd/uniform1.spd")
    sc.diffuse(0, "wall", half, val=1.0)
    m = MeshBuilder()
    m.add_uv_sphere((0, 0, 0), r, 128, 64, material=0, inward=True)
    sc.mesh("sphere_inside", "meshes/sphere_r2_inward.vsgf", m, d)
    sc.point_light("point", one, intensity, (0, 0, 0))
    sc.write(os.path.join(d, "point_in_sphere.xml"), ((0, 0, 1.0), (0, 0, -1), 60), 256, 256, spp=64,
             trace_depth=32, diff_depth=32)


def gaussian_lines_spd(path, lines, sigma):
    """A lamp of narrow Gaussian emission lines (centre nm, relative power), sampled every 0.25 nm
    within 6 sigma of a line and every 5 nm elsewhere, scaled to luminance 1."""
    lam = set(np.arange(360.0, 830.01, 5.0))
    for c, _ in lines:
        lam.update(np.round(np.arange(c - 6 * sigma, c + 6 * sigma + 1e-9, 0.25), 4))
    lam = np.array(sorted(l for l in lam if 360.0 <= l <= 830.0))
    val = np.zeros_like(lam)
    for c, w in lines:
        val += w * np.exp(-0.5 * ((lam - c) / sigma) ** 2)
    y = luminance(lam, val)
    desc = ", ".join(f"{c:g} nm x {w:g}" for c, w in lines)
    write_spd(path, lam, val / y, [f"three Gaussian emission lines, sigma {sigma:g} nm: {desc}",
                                   f"scaled by 1/{y:.6g} to luminance 1 (sum S*ybar / sum ybar, CIE 1931 2 deg, 360-830 nm)"])


def write_png_rgb8(path, rows):
    """Minimal 8-bit RGB PNG writer (zlib + struct; no imaging library needed). rows: list of lists
    of (r, g, b) tuples, 0..255."""
    import struct
    import zlib
    h, w = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(v for px in r for v in px) for r in rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(png)


# Saturated 4x4 colour chart (sRGB 8-bit, row-major from the top-left); the patch order is fixed
# (tests/integrators/test_fourier_auto_m.cpp reads patches by index).
CHART_COLOURS = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 0, 255),
                 (0, 255, 255), (255, 255, 0), (255, 128, 0), (128, 0, 255),
                 (0, 128, 0), (128, 0, 0), (0, 0, 128), (255, 0, 128),
                 (255, 255, 255), (128, 128, 128), (0, 255, 128), (128, 255, 0)]


def make_fourier_color():
    """Scenes for the colour-conversion, automatic-M and dispersion measurements
    (docs/integrators.md, docs/fourier.md)."""
    d = os.path.join(ROOT, "scenes", "fourier")
    spd = os.path.join(d, "spd")
    gaussian_lines_spd(os.path.join(spd, "lines_3gauss.spd"), [(450.0, 1.0), (545.0, 1.0), (611.0, 1.2)], 1.5)
    room, boxes = room_mesh(), boxes_mesh()

    sc = SceneXML("Line lamp: the Cornell box lit by a lamp of three Gaussian emission lines (sigma 1.5 nm; 450, "
                  "545, 611 nm), as in metal-halide and LED-phosphor lamps; luminance 1 x multiplier")
    cornell_materials(sc, "spd")
    s = sc.spectrum("lines_3gauss", "spd/lines_3gauss.spd")
    sc.mesh("room", "meshes/room.vsgf", room, d)
    sc.mesh("boxes", "meshes/boxes.vsgf", boxes, d)
    sc.rect_light("lamp_lines", s, 16.0, (0, 3.95, 0), 1.0)
    sc.write(os.path.join(d, "lines_lamp.xml"), CORNELL_CAMERA, 128, 128, spp=64)

    cc = {FLOOR: "white_9_5", CEILING: "white_9_5", BACK: "neutral_8", LEFT: "red", RIGHT: "green",
          SHORT_BOX: "yellow", TALL_BOX: "blue", SPHERE: "magenta"}
    for lamp, title in (("cie_a", "CIE illuminant A (incandescent, smooth)"),
                        ("cie_led_b3", "CIE LED-B3 (phosphor-converted LED, smooth)")):
        sc = SceneXML(f"Smooth lamp: ColorChecker reflectances (Ohta 1997) on every surface and a sphere (as "
                      f"scene2_peaks) under {title}")
        ids = {}
        for mid, col in cc.items():
            if col not in ids:
                ids[col] = sc.spectrum("colorchecker_" + col, f"spd/colorchecker_{col}.spd")
            sc.diffuse(mid, SURFACES[mid], ids[col])
        sl = sc.spectrum(lamp, f"spd/{lamp}.spd")
        sc.mesh("room", "meshes/room.vsgf", room, d)
        sc.mesh("boxes_sphere", "meshes/boxes_sphere.vsgf", boxes_mesh(with_sphere=True), d)
        sc.rect_light("lamp", sl, 16.0, (0, 3.95, 0), 1.0)
        name = "a_colorchecker.xml" if lamp == "cie_a" else "led_colorchecker.xml"
        sc.write(os.path.join(d, name), CORNELL_CAMERA, 128, 128, spp=64)

    # Colour-chart texture: 4x4 patches of 16x16 texels, nearest-neighbour at the patch borders is
    # irrelevant (the camera sees 16x16 pixels per patch, patches read from their centres).
    rows = []
    for py in range(4):
        for _ in range(16):
            rows.append([CHART_COLOURS[4 * py + px] for px in range(4) for _ in range(16)])
    write_png_rgb8(os.path.join(d, "textures", "chart_saturated_4x4.png"), rows)
    sc = SceneXML("Colour-chart texture: a diffuse quad with a saturated 4x4 sRGB colour chart "
                  "(textures/chart_saturated_4x4.png; colours listed in scripts/make_scenes.py) under a white sky "
                  "(RGB 1 1 1, i.e. D65-shaped); the camera looks straight at it, each patch 16x16 pixels")
    sc.textures = ['  <texture id="0" name="chart_saturated_4x4" loc="textures/chart_saturated_4x4.png" />']
    sc.materials.append('  <material id="0" name="chart" type="diffuse">\n'
                        '    <bsdf type="lambert" />\n'
                        '    <reflectance val="1">\n'
                        '      <texture id="0" type="texref" addressing_mode_u="clamp" addressing_mode_v="clamp" />\n'
                        '    </reflectance>\n'
                        '  </material>')
    m = MeshBuilder()
    # uv (0,0) at p0: the quad spans x, y in [-1, 1] at z = 0, facing +z; texture row 0 at v = 0.
    m.add_quad((-1, 1, 0), (-1, -1, 0), (1, -1, 0), (1, 1, 0), (0, 0, 1), 0)
    sc.mesh("chart", "meshes/chart_quad.vsgf", m, d)
    sc.lights.append('  <light id="0" name="sky" type="sky" shape="point" distribution="uniform" visible="1">\n'
                     '    <intensity>\n      <color val="1 1 1" />\n      <multiplier val="1" />\n    </intensity>\n'
                     '  </light>')
    sc.light_instances.append(f'    <instance_light id="0" light_id="0" matrix="{fmt_matrix(np.eye(4))}" lgroup_id="-1" />')
    # fov 2*atan(1/4) for the quad to fill the frame from z = 4.
    sc.write(os.path.join(d, "chart_texture.xml"), ((0, 0, 4), (0, 0, 0), float(np.degrees(2 * np.arctan(1 / 4)))),
             64, 64, spp=64, trace_depth=2, diff_depth=2)

    # Dispersive caustics: a dense-flint sphere on a white floor under a small bright lamp.
    lam, val = read_csv_column("ior/glass_SF11_n.csv", "n")
    write_spd(os.path.join(spd, "glass_sf11_n.spd"), lam, val, ["source: data/spectra/ior/glass_SF11_n.csv, column 'n' "
                                                                 "(Schott SF11 refractive index, unscaled)"])
    lamp_spd(os.path.join(spd, "cie_d65.spd"), "illuminants/cie_std_illum_D65_1nm.csv", "D65")
    sc = SceneXML("Dispersive caustics: a Schott SF11 glass sphere (r = 1, spectral IOR 1.87-1.76) over a white "
                  "diffuse floor, floating 0.6 above it, lit (ColorChecker white 9.5) under a small CIE D65 rect lamp, plus a dim D65 sky")
    white = sc.spectrum("colorchecker_white_9_5", "spd/colorchecker_white_9_5.spd")
    sf11 = sc.spectrum("glass_sf11_n", "spd/glass_sf11_n.spd")
    d65 = sc.spectrum("cie_d65", "spd/cie_d65.spd")
    sc.diffuse(0, "floor", white)
    sc.materials.append('  <material id="1" name="sf11" type="dielectric">\n'
                        f'    <int_ior val="1.78">\n      <spectrum id="{sf11}" type="ref" />\n    </int_ior>\n'
                        '    <ext_ior val="1" />\n'
                        '  </material>')
    m = MeshBuilder()
    a = 5.0
    m.add_quad((-a, 0, -a), (a, 0, -a), (a, 0, a), (-a, 0, a), (0, 1, 0), 0)
    sc.mesh("floor", "meshes/caustic_floor.vsgf", m, d)
    m = MeshBuilder()
    m.add_uv_sphere((0, 1.6, 0), 1.0, 128, 64, material=1)
    sc.mesh("sphere", "meshes/caustic_sphere.vsgf", m, d)
    sc.rect_light("lamp", d65, 400.0, (0.0, 7.0, -2.5), 0.15)
    sc.sky_light("sky", d65, 0.05)
    sc.write(os.path.join(d, "dispersive_caustics.xml"), ((0, 5.0, 5.0), (0, 0.4, 0), 40), 64, 64, spp=256,
             trace_depth=8, diff_depth=3)


if __name__ == "__main__":
    make_cornell()
    make_fourier()
    make_fourier_color()
