#!/usr/bin/env python3
"""Groups `perf report --sort symbol` outputs (scripts/profile_fourier.sh) into the parts of a path
sample and prints a markdown table: per configuration, the share of samples of each group and the
milliseconds that share stands for (samples x the sampling period)."""
import re
import sys

GROUPS = [  # (label, regex on the symbol), first match wins
    ("process start-up (dynamic linker)", r"do_lookup|_dl_|dl_|check_match|strcmp"),
    ("truncated product (kernels)", r"Product(Avx2|Avx512|Sse2)?<|productKernel|product(Into)?\b|::product"),
    ("addScaled / scaled / blend (kernels)", r"addScaled|scaledK|scaleInPlace|blend4"),
    ("colour (dot3, XYZ, MESE)", r"dot3|toXYZ|xyz|Mese|LinearColor|Clenshaw|evalSeries"),
    ("splat: exact film sums, deferred emitters (FourierRep::splat)", r"SampleFilm|toFixed|FixedSum|::splat"),
    ("Embree traversal", r"embree|rtc|BVH|Intersector|intersect|occluded"),
    ("materials / BSDF", r"Material|Lambert|BSDF|Ggx|GGX|Fresnel|evalCoefficients|conductor|diffuse"),
    ("spectra look-up (wavelength paths)", r"Spectral(Query|Param)|SpectrumGrid|Spec32|Sampled"),
    ("path tracer (remaining inlined code)", r"tracePixelSample|PathTracer"),
    ("sampler / camera / lights", r"Sampler|sobol|Camera|Light|sample"),
    ("load / prepare / projection", r"project|Projection|CoeffParam|load|parse|pugi|Vsgf|choose|Lut"),
    ("malloc / OS kernel / other", r"."),
]


def parse(path):
    total, period, rows = 0, 0.0, []
    with open(path) as f:
        for line in f:
            m = re.match(r"# Samples: (\d+)", line)
            if m:
                total = int(m.group(1))
            m = re.match(r"# Event count \(approx.\): (\d+)", line)
            if m:
                period = int(m.group(1))
            m = re.match(r"\s*([\d.]+)%\s+\[[.k]\]\s+(.*)$", line)
            if m:
                rows.append((float(m.group(1)), m.group(2).strip()))
    ms = period / 1e6 if period else 0.0  # cpu-clock counts nanoseconds
    return total, ms, rows


def main():
    d, names = sys.argv[1], sys.argv[2:]
    data = {n: parse(f"{d}/{n}.perf.txt") for n in names}
    share = {n: {g: 0.0 for g, _ in GROUPS} for n in names}
    top = {}
    for n in names:
        for pct, sym in data[n][2]:
            for g, rx in GROUPS:
                if re.search(rx, sym):
                    share[n][g] += pct
                    break
        top[n] = data[n][2][:8]
    print("| part of the sample | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for g, _ in GROUPS:
        cells = []
        for n in names:
            ms = data[n][1]
            cells.append(f"{share[n][g]:.1f} % ({share[n][g] * ms / 100:.0f} ms)")
        print(f"| {g} | " + " | ".join(cells) + " |")
    print("| **total (one thread)** | " + " | ".join(f"{data[n][1]:.0f} ms" for n in names) + " |")
    print()
    for n in names:
        print(f"top symbols, {n}: " + "; ".join(f"{s[:60]} {p:.1f} %" for p, s in top[n]))


if __name__ == "__main__":
    main()
