#!/usr/bin/python3
"""Fit the angular basis of the Belcour-Bati-Barla 2020 preintegrable Fresnel decomposition
(docs/math.md (8.8)-(8.10)) with the project's own data set, and write materials/belcour_table.cpp.

    F(mu; lambda) ~= c0 b0(mu) + c1 b1(mu) + c2 b2(mu) + c3 b3(mu),   mu = cos(theta)
    b0 = 1, c0 = F0, c1 = 1 - F0, (c2, c3) match F exactly at the peaks of b2, b3.

Training curves (all analytic, none of the measured metals used for the evaluation):
  * 900 dielectrics, eta uniform in [1.01, 3] (light from the outside);
  * 50 conductors from Gulbrandsen's (2014) reflectivity/edge-tint map with edge tint g = 1,
    r = F0 uniform in [0.05, 0.98]:
        n = g (1 - r)/(1 + r) + (1 - g)(1 + sqrt r)/(1 - sqrt r),  k = sqrt((r (n+1)^2 - (n-1)^2) / (1 - r))
    (g < 1 at large r gives n >> 3, dielectric-like curves that dip far below F0 and would dominate
    the SVD, so they are left out);
  * 50 conductors on a grid n in {0.1, 0.4, 0.8, 1.2, 1.6} x k in [1.5, 8] (10 values), the range
    of the usual metals.
Fit (plain SVD, no centring), on NMU nodes mu_j = j/(NMU-1):
  1. b1 = first right singular vector of the rows (F - F0)/(1 - F0), scaled to max |b1| = 1
     (it is ~ (1 - mu)^5; b1(0) = 1 and b1(1) = 0 come out of the data);
  2. residual rows R = F - F0 - (1 - F0) b1; b2, b3 = its first two right singular vectors, scaled to
     max |b| = 1 with a positive peak.
Evaluation: max |F_model - F_exact| over mu (on a 4x finer grid, the table linearly interpolated,
as in the C++ code) for the metals in data/spectra/ior (360-830 nm, 1 nm) and dielectrics.

Usage: /usr/bin/python3 scripts/fit_belcour.py [--check]   (--check: report only, write nothing)
Needs only numpy (Debian python3-numpy).
"""
import csv
import os
import sys

import numpy as np

NMU = 256
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "materials", "belcour_table.cpp")


def fresnel_complex(mu, eta):
    """Unpolarised Fresnel reflectance, outside index 1, complex relative IOR eta (docs/math.md (8.5))."""
    mu = np.clip(np.asarray(mu, dtype=float), 0.0, 1.0)
    eta = np.asarray(eta, dtype=complex)
    sin2t = (1.0 - mu * mu) / (eta * eta)
    cost = np.sqrt(1.0 - sin2t + 0j)
    rp = (eta * mu - cost) / (eta * mu + cost)
    rs = (mu - eta * cost) / (mu + eta * cost)
    return 0.5 * (np.abs(rp) ** 2 + np.abs(rs) ** 2)


def gulbrandsen(r, g):
    sr = np.sqrt(r)
    n = g * (1 - r) / (1 + r) + (1 - g) * (1 + sr) / (1 - sr)
    k = np.sqrt(np.maximum(0.0, (r * (n + 1) ** 2 - (n - 1) ** 2) / (1 - r)))
    return n, k


def training_etas():
    etas = [complex(e, 0) for e in np.linspace(1.01, 3.0, 900)]
    for r in np.linspace(0.05, 0.98, 50):
        n, k = gulbrandsen(r, 1.0)
        etas.append(complex(n, k))
    for n in (0.1, 0.4, 0.8, 1.2, 1.6):
        for k in np.linspace(1.5, 8.0, 10):
            etas.append(complex(n, k))
    return np.array(etas)


def fit():
    mu = np.linspace(0.0, 1.0, NMU)
    etas = training_etas()
    F = np.array([fresnel_complex(mu, e) for e in etas])
    F0 = F[:, -1:]  # mu = 1
    X = (F - F0) / (1 - F0)
    _, _, vt = np.linalg.svd(X, full_matrices=False)
    b1 = vt[0] / vt[0][np.argmax(np.abs(vt[0]))]
    R = F - F0 - (1 - F0) * b1[None, :]
    _, s, vt = np.linalg.svd(R, full_matrices=False)
    bs = []
    for v in vt[:2]:
        v = v / v[np.argmax(np.abs(v))]
        bs.append(v)
    return mu, b1, bs[0], bs[1], s


class Model:
    def __init__(self, mu, b1, b2, b3):
        self.mu, self.b1, self.b2, self.b3 = mu, b1, b2, b3
        self.ja, self.jb = int(np.argmax(np.abs(b2))), int(np.argmax(np.abs(b3)))
        self.A = np.array([[b2[self.ja], b3[self.ja]], [b2[self.jb], b3[self.jb]]])

    def coeffs(self, eta):
        F0 = fresnel_complex(1.0, eta)
        rhs = []
        for j in (self.ja, self.jb):
            m = self.mu[j]
            rhs.append(fresnel_complex(m, eta) - F0 - (1 - F0) * self.b1[j])
        c2, c3 = np.linalg.solve(self.A, np.array(rhs))
        return F0, 1 - F0, c2, c3

    def eval(self, mus, eta):
        c0, c1, c2, c3 = self.coeffs(eta)
        b = [np.interp(mus, self.mu, x) for x in (self.b1, self.b2, self.b3)]
        return c0 + c1 * b[0] + c2 * b[1] + c3 * b[2]


def read_metal(name):
    lam, n, k = [], [], []
    with open(os.path.join(ROOT, "data", "spectra", "ior", name)) as f:
        for row in csv.DictReader(f):
            lam.append(float(row["wavelength_nm"]))
            n.append(float(row["eta"]))
            k.append(float(row["k"]))
    grid = np.arange(360, 831, 1.0)
    return np.interp(grid, lam, n), np.interp(grid, lam, k)


def evaluate(model):
    mus = np.linspace(0.0, 1.0, 4 * (NMU - 1) + 1)
    res = {}
    for label, fn in (("Au", "metal_Au_eta_k.csv"), ("Cu", "metal_Cu_eta_k.csv"),
                      ("Ag", "metal_Ag_eta_k.csv"), ("Al", "metal_Al_eta_k.csv"),
                      ("CuZn", "metal_CuZn_eta_k.csv")):
        n, k = read_metal(fn)
        err, schl = 0.0, 0.0
        for ni, ki in zip(n, k):
            e = complex(ni, ki)
            Fx = fresnel_complex(mus, e)
            err = max(err, float(np.max(np.abs(model.eval(mus, e) - Fx))))
            F0 = fresnel_complex(1.0, e)
            schl = max(schl, float(np.max(np.abs(F0 + (1 - F0) * (1 - mus) ** 5 - Fx))))
        res[label] = (err, schl)
    for lo in (1.01, 1.2, 1.4):
        err, schl = 0.0, 0.0
        for e in np.linspace(lo, 3.0, 200):
            Fx = fresnel_complex(mus, complex(e, 0))
            err = max(err, float(np.max(np.abs(model.eval(mus, complex(e, 0)) - Fx))))
            F0 = fresnel_complex(1.0, complex(e, 0))
            schl = max(schl, float(np.max(np.abs(F0 + (1 - F0) * (1 - mus) ** 5 - Fx))))
        res["dielectric %.2f-3" % lo] = (err, schl)
    return res


def main():
    mu, b1, b2, b3, s = fit()
    model = Model(mu, b1, b2, b3)
    res = evaluate(model)
    print("residual singular values:", " ".join("%.4g" % x for x in s[:5]))
    print("peaks: b2 at mu = %.6f, b3 at mu = %.6f" % (mu[model.ja], mu[model.jb]))
    print("b1(0) = %.6f, b1(1) = %.3g, max|b1 - (1-mu)^5| = %.4f" % (b1[0], b1[-1], np.max(np.abs(b1 - (1 - mu) ** 5))))
    print("%-20s %12s %12s" % ("set", "belcour", "schlick"))
    for k, (e, sc) in res.items():
        print("%-20s %12.3e %12.3e" % (k, e, sc))
    if "--check" in sys.argv:
        return
    with open(OUT, "w") as f:
        f.write("// GENERATED by scripts/fit_belcour.py -- do not edit; rerun the script instead.\n")
        f.write("// Belcour-Bati-Barla 2020 preintegrable Fresnel basis b1..b3 (b0 = 1), fitted by this project:\n")
        f.write("// SVD over 900 dielectrics (eta in [1.01, 3]) + 50 Gulbrandsen g = 1 conductors (F0 in [0.05, 0.98])\n")
        f.write("// + 50 conductors n in [0.1, 1.6] x k in [1.5, 8]; %d nodes uniform in mu = cos(theta), mu_j = j/%d.\n" % (NMU, NMU - 1))
        f.write("// Max |F_model - F_exact| (script evaluation):\n")
        for k, (e, sc) in res.items():
            f.write("//   %-18s %.3e   (Schlick %.3e)\n" % (k, e, sc))
        f.write('#include "materials/belcour.h"\n\nnamespace hf::belcour {\n\n')
        f.write("const int kPeakNode[2] = {%d, %d};\n" % (model.ja, model.jb))
        f.write("const float kBasis[kNodes][3] = {\n")
        for j in range(NMU):
            f.write("    {%.9g, %.9g, %.9g},\n" % (b1[j], b2[j], b3[j]))
        f.write("};\n\n}  // namespace hf::belcour\n")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
