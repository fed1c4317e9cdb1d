#!/usr/bin/env python3
"""White-furnace check of the HydraAPI-tests furnace scenes (3dsMaxTests/331..344).

usage: scripts/corpus_furnaces.py DIR [--bin build/tools/hydra-fourier] [--div 4] [--spp 128]
                                  [--integrators spectral,spec32,fourier] [--out out/corpus_furnaces]

DIR is a checkout of Ray-Tracing-Systems/HydraAPI-tests or its 3dsMaxTests folder (read only; nothing
of it is copied). Each scene is rendered at the reference's size / div to PNG, then reference and
ours are cut into tiles (8 x 8 pixels of ours, the same area of the reference); the background is
the mean luminance of the four corner tiles. Printed per scene and integrator:
  ref dev   the reference's tile that deviates most from its background (signed fraction)
  ours dev  the same for our render
  vs ref    the largest |ours/ref - 1| over the tiles (ours against HydraCore2, tile by tile)
The reference is 8-bit with HydraCore2's tmGamma 2.2 (decoded as a power curve); ours is sRGB.
Pure Python (zlib), no numpy.
"""
import argparse, os, subprocess, sys, zlib, struct, time


def read_png(path):
    d = open(path, 'rb').read()
    if d[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError(path + ': not a PNG')
    pos, idat = 8, b''
    while pos < len(d):
        ln, = struct.unpack('>I', d[pos:pos + 4])
        t, c = d[pos + 4:pos + 8], d[pos + 8:pos + 8 + ln]
        pos += 12 + ln
        if t == b'IHDR':
            w, h, bd, ct, _, _, il = struct.unpack('>IIBBBBB', c)
            if bd != 8 or il != 0:
                raise ValueError(path + ': only 8-bit non-interlaced PNGs')
        elif t == b'IDAT':
            idat += c
    ch = {2: 3, 6: 4, 0: 1, 4: 2}[ct]
    raw = zlib.decompress(idat)
    stride, rows, prev, p = w * ch, [], bytearray(w * ch), 0
    for _ in range(h):
        f, line = raw[p], bytearray(raw[p + 1:p + 1 + stride])
        p += 1 + stride
        if f == 1:
            for i in range(ch, stride): line[i] = (line[i] + line[i - ch]) & 255
        elif f == 2:
            for i in range(stride): line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                a = line[i - ch] if i >= ch else 0
                line[i] = (line[i] + ((a + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - ch] if i >= ch else 0
                b, c = prev[i], (prev[i - ch] if i >= ch else 0)
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows


def srgb(v):
    v /= 255.0
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


def tiles(path, nx, ny, curve):
    w, h, ch, rows = read_png(path)
    lut = [curve(i) for i in range(256)]
    t = [[0.0] * nx for _ in range(ny)]
    for y in range(h):
        ty, r = min(ny - 1, y * ny // h), rows[y]
        for x in range(w):
            k = x * ch
            t[ty][min(nx - 1, x * nx // w)] += 0.2126 * lut[r[k]] + 0.7152 * lut[r[k + 1]] + 0.0722 * lut[r[k + 2]]
    for ty in range(ny):
        for tx in range(nx):
            t[ty][tx] /= (w / nx) * (h / ny)
    return t, w, h


def worst(t):
    bg = (t[0][0] + t[0][-1] + t[-1][0] + t[-1][-1]) / 4
    dev = max((v / bg - 1 for row in t for v in row), key=abs) if bg > 0 else float('nan')
    return bg, dev


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('dir')
    ap.add_argument('--bin', default='build/tools/hydra-fourier')
    ap.add_argument('--div', type=int, default=4)
    ap.add_argument('--spp', type=int, default=128)
    ap.add_argument('--integrators', default='spectral,spec32,fourier')
    ap.add_argument('--out', default='out/corpus_furnaces')
    a = ap.parse_args()
    root = a.dir if os.path.isdir(os.path.join(a.dir, 'Reference')) else os.path.join(a.dir, '3dsMaxTests')
    os.makedirs(a.out, exist_ok=True)
    scenes = sorted(s for s in os.listdir(root) if s[:3].isdigit() and 331 <= int(s[:3]) <= 344)
    print('| scene | integrator | ref dev | ours dev | ours vs ref (worst tile) | time |')
    print('|---|---|---|---|---|---|')
    for s in scenes:
        ref = os.path.join(root, 'Reference', s + '.png')
        rw, rh, _, _ = read_png(ref)
        w, h = rw // a.div, rh // a.div
        nx, ny = max(1, w // 8), max(1, h // 8)
        rt, _, _ = tiles(ref, nx, ny, lambda i: (i / 255.0) ** 2.2)
        rbg, rdev = worst(rt)
        for integ in a.integrators.split(','):
            png = os.path.join(a.out, s + '_' + integ + '.png')
            t0 = time.time()
            r = subprocess.run([a.bin, '-in', os.path.join(root, s, 'statex_00001.xml'), '-width', str(w), '-height',
                                str(h), '-spp', str(a.spp), '-integrator', integ, '-out', png, '--quiet'],
                               capture_output=True, text=True)
            dt = time.time() - t0
            if r.returncode != 0:
                print('| %s | %s | %+.3f | failed: %s | | |' % (s, integ, rdev, r.stderr.strip().splitlines()[-1:]))
                continue
            ot, _, _ = tiles(png, nx, ny, srgb)
            obg, odev = worst(ot)
            vs = max((abs((o / obg) / (q / rbg) - 1) for orow, rrow in zip(ot, rt) for o, q in zip(orow, rrow)
                      if q > 0.05 * rbg), default=float('nan'))
            print('| %s | %s | %+.3f | %+.3f | %.3f | %.1f s |' % (s, integ, rdev, odev, vs, dt))
            sys.stdout.flush()


if __name__ == '__main__':
    main()
