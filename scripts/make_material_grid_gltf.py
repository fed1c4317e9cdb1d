#!/usr/bin/python3
"""Lays out every material of a glTF file on a grid of quads, with a camera in front: a many-texture
benchmark scene made from any asset's materials and textures, without its geometry.

  /usr/bin/python3 scripts/make_material_grid_gltf.py SRC.gltf OUT_DIR/NAME.gltf [--columns 5] [--cells 8]

Each material gets one unit quad (split into CELLS x CELLS squares, uv 0..2 so that textures
repeat once), in row-major order; the textures and images of SRC are referenced where they are
(image uris are rewritten relative to the output file), so nothing is copied. The output is
NAME.gltf and NAME.bin. Used by docs/benchmarks.md ("Textured assets") to build SponzaMaterials
from the Khronos Sponza's 25 materials and 69 textures when Sponza's geometry is not at hand.
"""
import argparse
import json
import os
import struct


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src")
    ap.add_argument("out")
    ap.add_argument("--columns", type=int, default=5)
    ap.add_argument("--cells", type=int, default=8)
    a = ap.parse_args()
    src = json.load(open(a.src))
    materials = src.get("materials", [])
    if not materials:
        raise SystemExit(f"{a.src}: no materials")
    binbuf = bytearray()
    accessors, views = [], []

    def accessor(rows, fmt, typ, ctype, minmax=False):
        while len(binbuf) % 4:
            binbuf.append(0)
        off = len(binbuf)
        for r in rows:
            binbuf.extend(struct.pack("<" + fmt, *r))
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(binbuf) - off})
        acc = {"bufferView": len(views) - 1, "componentType": ctype, "count": len(rows), "type": typ}
        if minmax:
            acc["min"] = [min(r[k] for r in rows) for k in range(len(rows[0]))]
            acc["max"] = [max(r[k] for r in rows) for k in range(len(rows[0]))]
        accessors.append(acc)
        return len(accessors) - 1

    cols, N = a.columns, a.cells
    rows_count = (len(materials) + cols - 1) // cols
    prims = []
    for m in range(len(materials)):
        cx = (m % cols) * 1.1 - 0.55 * (cols - 1)
        cy = 0.55 * (rows_count - 1) - (m // cols) * 1.1
        pos, nrm, uv, idx = [], [], [], []
        for j in range(N + 1):
            for i in range(N + 1):
                u, v = i / N, j / N
                pos.append((cx - 0.5 + u, cy + 0.5 - v, 0.0))
                nrm.append((0.0, 0.0, 1.0))
                uv.append((2 * u, 2 * v))
        for j in range(N):
            for i in range(N):
                p = j * (N + 1) + i
                idx += [(p,), (p + N + 1,), (p + 1,), (p + 1,), (p + N + 1,), (p + N + 2,)]
        prims.append({"attributes": {"POSITION": accessor(pos, "fff", "VEC3", 5126, True),
                                     "NORMAL": accessor(nrm, "fff", "VEC3", 5126),
                                     "TEXCOORD_0": accessor(uv, "ff", "VEC2", 5126)},
                      "indices": accessor(idx, "H", "SCALAR", 5123), "material": m})
    while len(binbuf) % 4:
        binbuf.append(0)
    out_dir = os.path.dirname(os.path.abspath(a.out))
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(a.out))[0]
    with open(os.path.join(out_dir, stem + ".bin"), "wb") as f:
        f.write(binbuf)
    src_dir = os.path.dirname(os.path.abspath(a.src))
    images = []
    for im in src.get("images", []):
        im = dict(im)
        if "uri" in im and not im["uri"].startswith("data:"):
            im["uri"] = os.path.relpath(os.path.join(src_dir, im["uri"]), out_dir).replace(os.sep, "/")
        images.append(im)
    g = {"asset": {"version": "2.0", "generator": "make_material_grid_gltf.py"},
         "scene": 0, "scenes": [{"nodes": [0, 1]}],
         "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 1.1 * max(cols, rows_count) + 0.7]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.0, "znear": 0.05, "zfar": 100}}],
         "meshes": [{"primitives": prims}], "materials": materials, "textures": src.get("textures", []),
         "samplers": src.get("samplers", []), "images": images, "accessors": accessors, "bufferViews": views,
         "buffers": [{"uri": stem + ".bin", "byteLength": len(binbuf)}]}
    for k in ("extensionsUsed", "extensionsRequired"):
        if k in src:
            g[k] = src[k]
    json.dump(g, open(a.out, "w"), indent=1)
    print(f"{a.out}: {len(materials)} materials, {len(images)} images, {len(binbuf)} bytes of geometry")


if __name__ == "__main__":
    main()
