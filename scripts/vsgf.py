#!/usr/bin/python3
"""Writer (and reader, for checks) of HydraAPI `.vsgf` binary meshes.

Layout (little-endian, no padding), as in docs/scene-format.md:
  header (24 bytes): u64 fileSize (whole file, header included, as HydraAPI's own files do),
                     u32 vertexCount V, u32 indexCount I (= 3 x triangles), u32 materialsNum (0),
                     u32 flags (1 = has tangents, 8 = has no normals)
  float4 positions[V] (w = 1), float4 normals[V] (w = 0, absent with flag 8),
  float4 tangents[V] (w = 1, only with flag 1), float2 texcoords[V],
  u32 indices[I], u32 materialIds[I/3] (per triangle, ids of materials_lib).

Winding: the meshes of HydraCore3's own scenes list each triangle clockwise when seen from the
side its normals point to (cross(p1-p0, p2-p0) is opposite to the normal). `write_vsgf` keeps that
convention by default so our files look exactly like theirs to any loader.
"""
import struct

import numpy as np

FLAG_TANGENTS = 1
FLAG_NO_NORMALS = 8


def write_vsgf(path, positions, normals, indices, material_ids, texcoords=None, tangents=None,
               with_tangents=True):
    """positions, normals: (V,3); indices: (T,3); material_ids: (T,); texcoords: (V,2) or None.
    Tangents are written (flag 1) unless with_tangents is False; when not given they are any unit
    vector orthogonal to the normal."""
    P = np.asarray(positions, dtype=np.float32).reshape(-1, 3)
    N = np.asarray(normals, dtype=np.float32).reshape(-1, 3)
    idx = np.asarray(indices, dtype=np.uint32).reshape(-1, 3)
    mat = np.asarray(material_ids, dtype=np.uint32).reshape(-1)
    V, T = len(P), len(idx)
    assert N.shape == P.shape, "one normal per vertex"
    assert mat.shape == (T,), "one material id per triangle"
    assert idx.size == 0 or int(idx.max()) < V, "index out of range"
    UV = np.zeros((V, 2), np.float32) if texcoords is None else np.asarray(texcoords, np.float32).reshape(V, 2)
    flags = 0
    blocks = [np.hstack([P, np.ones((V, 1), np.float32)]), np.hstack([N, np.zeros((V, 1), np.float32)])]
    if with_tangents:
        flags |= FLAG_TANGENTS
        if tangents is None:
            tangents = _any_tangent(N)
        Tg = np.asarray(tangents, np.float32).reshape(V, 3)
        blocks.append(np.hstack([Tg, np.ones((V, 1), np.float32)]))
    blocks += [UV, idx.reshape(-1), mat]
    body = b"".join(np.ascontiguousarray(b).astype(b.dtype.newbyteorder("<")).tobytes() for b in blocks)
    size = 24 + len(body)
    with open(path, "wb") as f:
        f.write(struct.pack("<QIIII", size, V, 3 * T, 0, flags))
        f.write(body)
    return size


def read_vsgf(path):
    """Returns dict(positions, normals, tangents, texcoords, indices, material_ids)."""
    b = open(path, "rb").read()
    _, V, I, _, flags = struct.unpack("<QIIII", b[:24])
    o = 24

    def take(n, dtype, cols):
        nonlocal o
        a = np.frombuffer(b, dtype=dtype, count=n * cols, offset=o).reshape(n, cols) if cols > 1 else \
            np.frombuffer(b, dtype=dtype, count=n, offset=o)
        o += a.nbytes
        return a

    out = {"positions": take(V, "<f4", 4)[:, :3]}
    out["normals"] = None if flags & FLAG_NO_NORMALS else take(V, "<f4", 4)[:, :3]
    out["tangents"] = take(V, "<f4", 4)[:, :3] if flags & FLAG_TANGENTS else None
    out["texcoords"] = take(V, "<f4", 2)
    out["indices"] = take(I, "<u4", 1).reshape(-1, 3)
    out["material_ids"] = take(I // 3, "<u4", 1)
    assert o == len(b), f"{path}: {len(b) - o} trailing bytes"
    return out


def _any_tangent(N):
    a = np.where(np.abs(N[:, :1]) > 0.9, np.array([[0, 1, 0]], np.float32), np.array([[1, 0, 0]], np.float32))
    t = np.cross(a, N)
    t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
    return t.astype(np.float32)


class MeshBuilder:
    """Collects quads/triangles with flat or smooth normals, then writes one .vsgf."""

    def __init__(self):
        self.P, self.N, self.UV, self.idx, self.mat = [], [], [], [], []

    def _add_vertex(self, p, n, uv):
        self.P.append(p)
        self.N.append(n)
        self.UV.append(uv)
        return len(self.P) - 1

    def add_quad(self, p0, p1, p2, p3, normal, material):
        """A planar quad p0 p1 p2 p3 (in order around it) with the given unit normal; the triangles
        are wound clockwise as seen from the normal's side (HydraCore3's convention)."""
        n = np.asarray(normal, float)
        n = n / np.linalg.norm(n)
        q = [np.asarray(p, float) for p in (p0, p1, p2, p3)]
        if np.dot(np.cross(q[1] - q[0], q[2] - q[0]), n) > 0:  # counter-clockwise: reverse
            q = q[::-1]
        uvs = [(0, 0), (0, 1), (1, 1), (1, 0)]
        v = [self._add_vertex(q[i], n, uvs[i]) for i in range(4)]
        self.idx += [(v[0], v[1], v[2]), (v[0], v[2], v[3])]
        self.mat += [material, material]

    def add_box(self, center, size, angle_deg, materials):
        """Axis-aligned box of size (sx, sy, sz) rotated by angle_deg about +y, outward normals.
        materials: one id, or a dict face -> id with faces +x -x +y -y +z -z."""
        c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
        R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        h = np.asarray(size, float) / 2
        C = np.asarray(center, float)
        for axis in range(3):
            for sign in (1, -1):
                face = ("+" if sign > 0 else "-") + "xyz"[axis]
                mid = np.zeros(3)
                mid[axis] = sign * h[axis]
                u, w = [(a) for a in range(3) if a != axis]
                du, dw = np.zeros(3), np.zeros(3)
                du[u], dw[w] = h[u], h[w]
                corners = [mid - du - dw, mid + du - dw, mid + du + dw, mid - du + dw]
                n = np.zeros(3)
                n[axis] = sign
                m = materials[face] if isinstance(materials, dict) else materials
                self.add_quad(*[C + R @ p for p in corners], normal=R @ n, material=m)

    def add_uv_sphere(self, center, radius, n_phi, n_theta, material, inward=False):
        """UV sphere with smooth normals (outward, or inward for a sphere seen from inside)."""
        base = len(self.P)
        sign = -1.0 if inward else 1.0
        for i in range(n_theta + 1):
            th = np.pi * i / n_theta
            for j in range(n_phi + 1):
                ph = 2 * np.pi * j / n_phi
                d = np.array([np.sin(th) * np.cos(ph), np.cos(th), np.sin(th) * np.sin(ph)])
                self._add_vertex(np.asarray(center, float) + radius * d, sign * d, (j / n_phi, i / n_theta))
        row = n_phi + 1
        for i in range(n_theta):
            for j in range(n_phi):
                a, b, c, d = base + i * row + j, base + i * row + j + 1, base + (i + 1) * row + j + 1, base + (i + 1) * row + j
                for tri in ((a, b, c), (a, c, d)):
                    if (i == 0 and tri == (a, b, c)) or (i == n_theta - 1 and tri == (a, c, d)):
                        continue  # degenerate triangles at the poles
                    p = [np.asarray(self.P[k]) for k in tri]
                    nrm = np.asarray(self.N[tri[0]]) + np.asarray(self.N[tri[1]]) + np.asarray(self.N[tri[2]])
                    if np.dot(np.cross(p[1] - p[0], p[2] - p[0]), nrm) > 0:
                        tri = (tri[0], tri[2], tri[1])
                    self.idx.append(tri)
                    self.mat.append(material)

    def triangle_count(self):
        return len(self.idx)

    def write(self, path):
        return write_vsgf(path, np.array(self.P), np.array(self.N), np.array(self.idx, np.uint32),
                          np.array(self.mat, np.uint32), texcoords=np.array(self.UV))
