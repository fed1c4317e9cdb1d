#!/usr/bin/python3
"""Writes the project's own small glTF 2.0 test scenes into tests/data/gltf/ (committed).

  python3 scripts/make_gltf_tests.py [OUT_DIR]

Scenes (all in metres, +Y up, the glTF front +Z):
  textured_box.gltf        indexed box, normals, uvs, base colour texture (external .bin + .png)
  multi_primitive.gltf     one mesh, three primitives/materials: indexed with normals, non-indexed
                           without normals (generated), a triangle strip; buffer as a data: URI
  hierarchy.gltf           node tree with TRS and matrix transforms, one mesh instanced by three
                           nodes, a perspective camera, KHR_lights_punctual point/spot/directional
  emissive_quad.gltf       an emissive quad (KHR_materials_emissive_strength) over a floor, camera
  embedded.glb             binary glTF: buffer and PNG images in the GLB chunk; alpha MASK cut-out,
                           a normal map with TANGENTs, KHR_texture_transform, sampler clamp
  furnace_sphere.gltf      a white gltf-material sphere and no light (default environment): furnace
  furnace_glass.gltf       the same with a clear transmissive glass sphere (transmission 1, ior 1.5)
  transmission.gltf        KHR_materials_transmission + KHR_materials_ior sphere in front of a wall
  cameras.gltf             two cameras (perspective "Persp", orthographic "Ortho"), no light
  malformed/*.gltf         one defect each (missing buffer, accessor out of range, bad index, NaN
                           position, unsupported required extension, missing node, node cycle)
Only the standard library is used (PNGs are written with zlib).
"""
import base64
import json
import math
import os
import struct
import sys
import zlib


def png_bytes(w, h, pixel):
    """RGBA8 PNG; pixel(x, y) -> (r, g, b, a) in 0..255."""
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        for x in range(w):
            raw.extend(bytes(pixel(x, y)))

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")


class Builder:
    """Accumulates one binary buffer, its bufferViews and accessors."""

    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def _align(self):
        while len(self.bin) % 4:
            self.bin.append(0)

    def view(self, data, target=None):
        self._align()
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            v["target"] = target
        self.bin.extend(data)
        self.views.append(v)
        return len(self.views) - 1

    def floats(self, rows, typ, minmax=False):
        n = len(rows[0])
        data = b"".join(struct.pack("<%df" % n, *r) for r in rows)
        a = {"bufferView": self.view(data, 34962), "componentType": 5126, "count": len(rows), "type": typ}
        if minmax:
            a["min"] = [min(r[k] for r in rows) for k in range(n)]
            a["max"] = [max(r[k] for r in rows) for k in range(n)]
        self.accessors.append(a)
        return len(self.accessors) - 1

    def indices(self, idx, ctype=5123):
        fmt = {5121: "B", 5123: "H", 5125: "I"}[ctype]
        data = struct.pack("<%d%s" % (len(idx), fmt), *idx)
        self.accessors.append({"bufferView": self.view(data, 34963), "componentType": ctype, "count": len(idx), "type": "SCALAR"})
        return len(self.accessors) - 1


def box(size=1.0):
    """24 vertices (per face), 36 indices; returns P, N, UV, TANGENT, idx."""
    h = size / 2
    faces = [((1, 0, 0), (0, 0, -1)), ((-1, 0, 0), (0, 0, 1)), ((0, 1, 0), (1, 0, 0)), ((0, -1, 0), (1, 0, 0)),
             ((0, 0, 1), (1, 0, 0)), ((0, 0, -1), (-1, 0, 0))]
    P, N, UV, T, idx = [], [], [], [], []
    for n, t in faces:
        b = (n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0])
        base = len(P)
        for (su, sv), uv in zip([(-1, -1), (1, -1), (1, 1), (-1, 1)], [(0, 1), (1, 1), (1, 0), (0, 0)]):
            P.append(tuple(h * (n[k] + su * t[k] + sv * b[k]) for k in range(3)))
            N.append(n)
            UV.append(uv)
            T.append(t + (1.0,))
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return P, N, UV, T, idx


def sphere(r=1.0, nu=32, nv=16):
    P, N, UV, idx = [], [], [], []
    for j in range(nv + 1):
        th = math.pi * j / nv
        for i in range(nu + 1):
            ph = 2 * math.pi * i / nu
            n = (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
            P.append(tuple(r * c for c in n))
            N.append(n)
            UV.append((i / nu, j / nv))
    for j in range(nv):
        for i in range(nu):
            a, b = j * (nu + 1) + i, j * (nu + 1) + i + 1
            c, d = (j + 1) * (nu + 1) + i + 1, (j + 1) * (nu + 1) + i
            idx += [a, d, c, a, c, b]
    return P, N, UV, idx


def quad(w, d, y=0.0):
    P = [(-w, y, d), (w, y, d), (w, y, -d), (-w, y, -d)]
    return P, [(0, 1, 0)] * 4, [(0, 1), (1, 1), (1, 0), (0, 0)], [0, 1, 2, 0, 2, 3]


def finish(gltf, b, out, name, uri=None, glb=False):
    gltf.setdefault("asset", {"version": "2.0", "generator": "hydra-fourier scripts/make_gltf_tests.py"})
    gltf["bufferViews"] = b.views
    gltf["accessors"] = b.accessors
    if glb:
        b._align()
        gltf["buffers"] = [{"byteLength": len(b.bin)}]
        js = json.dumps(gltf, separators=(",", ":")).encode()
        js += b" " * ((4 - len(js) % 4) % 4)
        body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(b.bin), b"BIN\0") + bytes(b.bin)
        data = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
        return
    if uri is None:
        gltf["buffers"] = [{"byteLength": len(b.bin), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(b.bin)).decode()}]
    else:
        gltf["buffers"] = [{"byteLength": len(b.bin), "uri": uri}]
        with open(os.path.join(out, uri), "wb") as f:
            f.write(bytes(b.bin))
    with open(os.path.join(out, name), "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


def checker(n=8, a=(230, 40, 30), c=(240, 230, 200)):
    return lambda x, y: (a if ((x // (n // 2 if n > 2 else 1)) + (y // (n // 2 if n > 2 else 1))) % 2 else c) + (255,)


def textured_box(out):
    b = Builder()
    P, N, UV, T, idx = box(1.0)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3"),
                           "TEXCOORD_0": b.floats(UV, "VEC2")}, "indices": b.indices(idx), "material": 0}
    with open(os.path.join(out, "textured_box.png"), "wb") as f:
        f.write(png_bytes(8, 8, lambda x, y: ((220, 60, 40) if (x // 2 + y // 2) % 2 else (40, 90, 220)) + (255,)))
    g = {"scene": 0, "scenes": [{"nodes": [0]}],
         "nodes": [{"name": "box", "mesh": 0, "rotation": [0.0, 0.3826834, 0.0, 0.9238795]}],
         "meshes": [{"name": "box", "primitives": [prim]}],
         "materials": [{"name": "checker", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0,
                                                                     "roughnessFactor": 0.8}}],
         "textures": [{"source": 0}], "images": [{"uri": "textured_box.png"}]}
    finish(g, b, out, "textured_box.gltf", uri="textured_box.bin")


def multi_primitive(out):
    b = Builder()
    P, N, UV, T, idx = box(0.8)
    p0 = {"attributes": {"POSITION": b.floats([(x - 0.6, y, z) for x, y, z in P], "VEC3", True), "NORMAL": b.floats(N, "VEC3")},
          "indices": b.indices(idx, 5121), "material": 0}
    # non-indexed sphere without normals (generated): flat triangles
    SP, SN, SUV, sidx = sphere(0.45, 12, 6)
    flat = [tuple(SP[i][k] + (0.6 if k == 0 else 0) for k in range(3)) for i in sidx]
    p1 = {"attributes": {"POSITION": b.floats(flat, "VEC3", True)}, "material": 1}
    # triangle strip quad on the floor, uint32 indices
    strip = [(-1.5, -0.5, 1.0), (1.5, -0.5, 1.0), (-1.5, -0.5, -1.0), (1.5, -0.5, -1.0)]
    p2 = {"attributes": {"POSITION": b.floats(strip, "VEC3", True), "NORMAL": b.floats([(0, 1, 0)] * 4, "VEC3")},
          "indices": b.indices([0, 1, 2, 3], 5125), "mode": 5, "material": 2}
    g = {"scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
         "meshes": [{"name": "three", "primitives": [p0, p1, p2]}],
         "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0.0}},
                       {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.78, 0.34, 1], "metallicFactor": 1.0,
                                                                  "roughnessFactor": 0.3}},
                       {"name": "grey", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0.0,
                                                                  "roughnessFactor": 1.0}}]}
    finish(g, b, out, "multi_primitive.gltf")


def hierarchy(out):
    b = Builder()
    P, N, UV, T, idx = box(0.5)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3")}, "indices": b.indices(idx), "material": 0}
    FP, FN, FUV, fidx = quad(3, 3, -0.25)
    floor = {"attributes": {"POSITION": b.floats(FP, "VEC3", True), "NORMAL": b.floats(FN, "VEC3")}, "indices": b.indices(fidx), "material": 1}
    c, s = math.cos(0.5), math.sin(0.5)
    # column-major matrix: rotation about Y by 0.5 rad, then translation (0, 0, -1)
    mat = [c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, 0, 0, -1, 1]
    g = {"scene": 0, "scenes": [{"nodes": [0, 5, 6, 7, 8]}],
         "extensionsUsed": ["KHR_lights_punctual"],
         "extensions": {"KHR_lights_punctual": {"lights": [
             {"name": "bulb", "type": "point", "color": [1.0, 0.9, 0.8], "intensity": 3.0},
             {"name": "spot", "type": "spot", "intensity": 8.0, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}},
             {"name": "sun", "type": "directional", "color": [1, 1, 1], "intensity": 0.5}]}},
         "nodes": [
             {"name": "group", "translation": [0.0, 0.0, 0.0], "scale": [1.0, 1.0, 1.0], "children": [1, 2, 3]},
             {"name": "left", "mesh": 0, "translation": [-0.8, 0.0, 0.0]},
             {"name": "right", "mesh": 0, "translation": [0.8, 0.0, 0.0], "rotation": [0.0, 0.3826834, 0.0, 0.9238795]},
             {"name": "back", "matrix": mat, "children": [4]},
             {"name": "back_box", "mesh": 0, "scale": [1.0, 2.0, 1.0], "translation": [0.0, 0.25, 0.0]},
             {"name": "floor", "mesh": 1},
             {"name": "CameraNode", "camera": 0, "translation": [0.0, 1.2, 3.5], "rotation": [-0.1673, 0.0, 0.0, 0.9859]},
             {"name": "lamp", "translation": [0.0, 1.5, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
             {"name": "lights", "children": [9, 10]},
             {"name": "spot_node", "translation": [0.0, 2.5, 0.0], "rotation": [-0.7071068, 0.0, 0.0, 0.7071068],
              "extensions": {"KHR_lights_punctual": {"light": 1}}},
             {"name": "sun_node", "rotation": [-0.3826834, 0.0, 0.0, 0.9238795], "extensions": {"KHR_lights_punctual": {"light": 2}}}],
         "cameras": [{"name": "MainCamera", "type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.05, "aspectRatio": 1.5}}],
         "meshes": [{"name": "cube", "primitives": [prim]}, {"name": "floor", "primitives": [floor]}],
         "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0.0}},
                       {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.4, 0.5, 0.4, 1], "metallicFactor": 0.0,
                                                                   "roughnessFactor": 0.9}}]}
    finish(g, b, out, "hierarchy.gltf")


def emissive_quad(out):
    b = Builder()
    QP = [(-0.5, 1.5, 0.5), (0.5, 1.5, 0.5), (0.5, 1.5, -0.5), (-0.5, 1.5, -0.5)]
    q = {"attributes": {"POSITION": b.floats(QP, "VEC3", True), "NORMAL": b.floats([(0, -1, 0)] * 4, "VEC3")},
         "indices": b.indices([0, 2, 1, 0, 3, 2]), "material": 0}
    FP, FN, FUV, fidx = quad(2, 2, 0.0)
    f = {"attributes": {"POSITION": b.floats(FP, "VEC3", True), "NORMAL": b.floats(FN, "VEC3")}, "indices": b.indices(fidx), "material": 1}
    g = {"scenes": [{"nodes": [0, 1, 2]}], "extensionsUsed": ["KHR_materials_emissive_strength"],
         "nodes": [{"name": "lamp", "mesh": 0}, {"name": "floor", "mesh": 1},
                   {"name": "cam", "camera": 0, "translation": [0, 2.2, 3.0], "rotation": [-0.3007058, 0, 0, 0.953717]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01}}],
         "meshes": [{"name": "lamp", "primitives": [q]}, {"name": "floor", "primitives": [f]}],
         "materials": [{"name": "emitter", "emissiveFactor": [1.0, 0.8, 0.6],
                        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4.0}},
                        "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0}},
                       {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1], "metallicFactor": 0.0}}]}
    finish(g, b, out, "emissive_quad.gltf")


def embedded_glb(out):
    b = Builder()
    P, N, UV, T, idx = box(1.0)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3"), "TEXCOORD_0": b.floats(UV, "VEC2"),
                           "TANGENT": b.floats(T, "VEC4")}, "indices": b.indices(idx), "material": 0}
    # a cut-out card in front of the box
    CP = [(-0.6, -0.6, 0.9), (0.6, -0.6, 0.9), (0.6, 0.6, 0.9), (-0.6, 0.6, 0.9)]
    card = {"attributes": {"POSITION": b.floats(CP, "VEC3", True), "NORMAL": b.floats([(0, 0, 1)] * 4, "VEC3"),
                           "TEXCOORD_0": b.floats([(0, 1), (1, 1), (1, 0), (0, 0)], "VEC2")},
            "indices": b.indices([0, 1, 2, 0, 2, 3]), "material": 1}
    albedo = png_bytes(8, 8, lambda x, y: ((200, 200, 60) if (x + y) % 2 else (60, 160, 200)) + (255,))
    # bumps: normal map (tangent space, +Z up) with a slanted pattern
    normal = png_bytes(8, 8, lambda x, y: ((200, 128, 220) if x % 4 < 2 else (56, 128, 220)) + (255,))
    # alpha: a disc (opaque inside)
    mask = png_bytes(16, 16, lambda x, y: (255, 255, 255, 255 if (x - 7.5) ** 2 + (y - 7.5) ** 2 < 36 else 0))
    views = [b.view(albedo), b.view(normal), b.view(mask)]
    g = {"scenes": [{"nodes": [0]}], "extensionsUsed": ["KHR_texture_transform"],
         "nodes": [{"name": "root", "mesh": 0, "rotation": [0.1, 0.3, 0.0, 0.9486833]}],
         "meshes": [{"name": "box", "primitives": [prim, card]}],
         "materials": [{"name": "bumpy", "normalTexture": {"index": 1, "scale": 0.8},
                        "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {
                            "offset": [0.25, 0.0], "rotation": 0.3, "scale": [2.0, 2.0]}}}, "metallicFactor": 0.0, "roughnessFactor": 0.5}},
                       {"name": "cutout", "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": True,
                        "pbrMetallicRoughness": {"baseColorTexture": {"index": 2}, "baseColorFactor": [0.9, 0.3, 0.3, 1.0],
                                                 "metallicFactor": 0.0}}],
         "samplers": [{"wrapS": 33071, "wrapT": 33648}],
         "textures": [{"source": 0}, {"source": 1, "sampler": 0}, {"source": 2}],
         "images": [{"bufferView": views[0], "mimeType": "image/png", "name": "albedo"},
                    {"bufferView": views[1], "mimeType": "image/png", "name": "normal"},
                    {"bufferView": views[2], "mimeType": "image/png", "name": "mask"}]}
    finish(g, b, out, "embedded.glb", glb=True)


def furnace_sphere(out):
    b = Builder()
    P, N, UV, idx = sphere(1.0, 48, 24)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3")}, "indices": b.indices(idx), "material": 0}
    g = {"scenes": [{"nodes": [0, 1]}],
         "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 4]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.01}}],
         "meshes": [{"primitives": [prim]}],
         "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0,
                                                                   "roughnessFactor": 0.5}}]}
    finish(g, b, out, "furnace_sphere.gltf")


def furnace_glass(out):
    b = Builder()
    P, N, UV, idx = sphere(1.0, 48, 24)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3")}, "indices": b.indices(idx), "material": 0}
    g = {"scenes": [{"nodes": [0, 1]}], "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_ior"],
         "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 4]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.01}}],
         "meshes": [{"primitives": [prim]}],
         "materials": [{"name": "clear_glass", "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                                                               "KHR_materials_ior": {"ior": 1.5}},
                        "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.0}}]}
    finish(g, b, out, "furnace_glass.gltf")


def transmission(out):
    b = Builder()
    P, N, UV, idx = sphere(0.6, 32, 16)
    s = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3")}, "indices": b.indices(idx), "material": 0}
    WP = [(-2, -1, -1), (2, -1, -1), (2, 2, -1), (-2, 2, -1)]
    w = {"attributes": {"POSITION": b.floats(WP, "VEC3", True), "NORMAL": b.floats([(0, 0, 1)] * 4, "VEC3")},
         "indices": b.indices([0, 1, 2, 0, 2, 3]), "material": 1}
    g = {"scenes": [{"nodes": [0, 1, 2]}], "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_ior"],
         "nodes": [{"mesh": 0}, {"mesh": 1}, {"camera": 0, "translation": [0, 0.3, 3]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.01}}],
         "meshes": [{"primitives": [s]}, {"primitives": [w]}],
         "materials": [{"name": "glass", "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                                                         "KHR_materials_ior": {"ior": 1.45}},
                        "pbrMetallicRoughness": {"baseColorFactor": [0.9, 1.0, 0.95, 1], "metallicFactor": 0.0, "roughnessFactor": 0.0}},
                       {"name": "wall", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.3, 0.2, 1], "metallicFactor": 0.0}}]}
    finish(g, b, out, "transmission.gltf")


def cameras(out):
    b = Builder()
    P, N, UV, T, idx = box(1.0)
    prim = {"attributes": {"POSITION": b.floats(P, "VEC3", True), "NORMAL": b.floats(N, "VEC3")}, "indices": b.indices(idx)}
    g = {"scenes": [{"nodes": [0, 1, 2]}],
         "nodes": [{"mesh": 0}, {"name": "PerspNode", "camera": 0, "translation": [0, 0, 4]},
                   {"name": "OrthoNode", "camera": 1, "translation": [4, 0, 0], "rotation": [0, 0.7071068, 0, 0.7071068]}],
         "cameras": [{"name": "Persp", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.01}},
                     {"name": "Ortho", "type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.01, "zfar": 10}}],
         "meshes": [{"primitives": [prim]}]}
    finish(g, b, out, "cameras.gltf")


def malformed(out):
    d = os.path.join(out, "malformed")
    os.makedirs(d, exist_ok=True)

    def base():
        b = Builder()
        P = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
        pa = b.floats(P, "VEC3", True)
        ia = b.indices([0, 1, 2])
        g = {"scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
             "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": pa}, "indices": ia}]}]}
        return g, b

    g, b = base()
    finish(g, b, d, "missing_buffer.gltf", uri="missing_buffer.bin")
    os.remove(os.path.join(d, "missing_buffer.bin"))

    g, b = base()
    b.accessors[0]["count"] = 1000  # 1000 VEC3 floats do not fit the 36-byte view
    finish(g, b, d, "accessor_out_of_range.gltf")

    g, b = base()
    b.bin[b.views[1]["byteOffset"] + 2:b.views[1]["byteOffset"] + 4] = struct.pack("<H", 7)  # index 7 of 3 vertices
    finish(g, b, d, "bad_index.gltf")

    g, b = base()
    b.bin[b.views[0]["byteOffset"] + 12:b.views[0]["byteOffset"] + 16] = struct.pack("<f", float("nan"))
    finish(g, b, d, "nan_position.gltf")

    g, b = base()
    g["extensionsUsed"] = ["KHR_draco_mesh_compression", "EXT_made_up"]
    g["extensionsRequired"] = ["KHR_draco_mesh_compression", "EXT_made_up"]
    finish(g, b, d, "required_extension.gltf")

    g, b = base()
    g["extensionsUsed"] = ["EXT_optional_thing"]
    finish(g, b, d, "optional_extension.gltf")

    g, b = base()
    g["scenes"] = [{"nodes": [0, 5]}]
    finish(g, b, d, "missing_node.gltf")

    g, b = base()
    g["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
    finish(g, b, d, "node_cycle.gltf")

    g, b = base()
    b.views[0]["buffer"] = 3
    finish(g, b, d, "bad_buffer_index.gltf")

    g, b = base()
    png = png_bytes(2, 2, lambda x, y: (255, 0, 0, 255))
    iv = b.view(png)
    b.views[iv]["byteLength"] = 100000  # far past the end of the buffer
    g["images"] = [{"bufferView": iv, "mimeType": "image/png"}]
    g["textures"] = [{"source": 0}]
    g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g["meshes"][0]["primitives"][0]["material"] = 0
    finish(g, b, d, "image_view_out_of_range.gltf")

    with open(os.path.join(d, "not_json.gltf"), "w") as f:
        f.write("{ this is not json\n")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "gltf")
    os.makedirs(out, exist_ok=True)
    for fn in (textured_box, multi_primitive, hierarchy, emissive_quad, embedded_glb, furnace_sphere, furnace_glass, transmission,
               cameras, malformed):
        fn(out)
    print("wrote", os.path.normpath(out))


if __name__ == "__main__":
    main()
