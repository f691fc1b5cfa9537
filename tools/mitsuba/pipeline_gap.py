#!/usr/bin/env python3
"""How far Mitsuba 3's colour pipeline sits from prism's exact target, for the spectra of the
Mitsuba fixtures: the part of prism-vs-Mitsuba differences that no renderer
fix removes.

Mitsuba 3 (include/mitsuba/core/spectrum.h, 3.9.1): a pixel's XYZ is the Monte Carlo estimate
of the continuous integral of (CIE 1931 table at 5 nm, linearly interpolated) x L(λ) over
360–830 nm, times MI_CIE_Y_NORMALIZATION = 1/106.7502593994140625, and linear sRGB is that XYZ
through the 6-digit matrix (3.240479, -1.537150, ...). prism (conventions §1): the 1 nm sum
Σ L(λ) cmf(λ) / Σ ȳ(λ) and the IEC 4-digit matrix. Both are applied here to the same L(λ) and
the outputs compared with the project's ΔE00 (conventions §5).

Run: python3 tools/mitsuba/pipeline_gap.py   (numpy + colour-science)
"""
import numpy as np
import colour

CMF = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
L1 = np.arange(360, 831)
C1 = CMF.values  # 471 x 3, 1 nm
L5 = np.arange(360, 831, 5)
C5 = C1[::5]  # Mitsuba's 95-entry table (every 5th row of the 1 nm table)
Y_NORM_MI = 1.0 / 106.7502593994140625
M6 = np.array([[3.240479, -1.537150, -0.498535], [-0.969256, 1.875991, 0.041556], [0.055648, -0.204043, 1.057311]])
M4 = np.array([[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]])
M4_INV = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
D65_MI = np.array([46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118, 54.6482, 68.7015, 82.7549, 87.1204, 91.486,
                   92.4589, 93.4318, 90.057, 86.6823, 95.7736, 104.865, 110.936, 117.008, 117.41, 117.812, 116.336,
                   114.861, 115.392, 115.923, 112.367, 108.811, 109.082, 109.354, 108.578, 107.802, 106.296, 104.79,
                   106.239, 107.689, 106.047, 104.405, 104.225, 104.046, 102.023, 100.0, 98.1671, 96.3342, 96.0611,
                   95.788, 92.2368, 88.6856, 89.3459, 90.0062, 89.8026, 89.5991, 88.6489, 87.6987, 85.4936, 83.2886,
                   83.4939, 83.6992, 81.863, 80.0268, 80.1207, 80.2146, 81.2462, 82.2778, 80.281, 78.2842, 74.0027,
                   69.7213, 70.6652, 71.6091, 72.979, 74.349, 67.9765, 61.604, 65.7448, 69.8856, 72.4863, 75.087,
                   69.3398, 63.5927, 55.0054, 46.4182, 56.6118, 66.8054, 65.0941, 63.3828, 63.8434, 64.304, 61.8779,
                   59.4519, 55.7054, 51.959, 54.6998, 57.4406, 58.8765, 60.3125]) / 98.99741751876255

FINE = np.linspace(360, 830, 470 * 200 + 1)  # 0.005 nm: the continuous integral to ~1e-9


def pl(lam, x, y, zero=True):
    v = np.interp(lam, x, y)
    if zero:
        v = np.where((lam < x[0]) | (lam > x[-1]), 0.0, v)
    return v


def mitsuba_rgb(L):
    """L: function of λ (array) -> radiance. Mitsuba's expected pixel value."""
    l = L(FINE)
    xyz = np.array([np.trapezoid(pl(FINE, L5, C5[:, i]) * l, FINE) for i in range(3)]) * Y_NORM_MI
    return M6 @ xyz


def mitsuba_parts(L, norm=True, matrix=True, cmf5=True):
    """Mitsuba's pipeline with one of its three ingredients replaced by prism's."""
    if cmf5:
        l = L(FINE)
        xyz = np.array([np.trapezoid(pl(FINE, L5, C5[:, i]) * l, FINE) for i in range(3)])
        ysum = np.trapezoid(pl(FINE, L5, C5[:, 1]), FINE)
    else:
        l = L(L1.astype(float))
        xyz = (C1 * l[:, None]).sum(axis=0)
        ysum = C1[:, 1].sum()
    xyz = xyz * (Y_NORM_MI if norm else 1.0 / ysum)
    return (M6 if matrix else M4) @ xyz


def prism_rgb(L):
    l = L(L1.astype(float))
    xyz = (C1 * l[:, None]).sum(axis=0) / C1[:, 1].sum()
    return M4 @ xyz


def de(a, b):
    la = colour.XYZ_to_Lab(M4_INV @ a, [0.3127, 0.3290])
    lb = colour.XYZ_to_Lab(M4_INV @ b, [0.3127, 0.3290])
    return float(colour.delta_E(la, lb, method="CIE 2000"))


def d65(lam):
    return pl(lam, L5, D65_MI)


def cu_r(lam):
    # Cu:mitsuba normal-incidence reflectance (luxpop n, k), from prism's shared data
    rows = [r.split(",") for r in open("spectra/metals/Cu_pbrt-v4.csv") if r[:1].isdigit()]
    t = np.array(rows, dtype=float)
    n, k = np.interp(lam, t[:, 0], t[:, 1]), np.interp(lam, t[:, 0], t[:, 2])
    return ((n - 1) ** 2 + k ** 2) / ((n + 1) ** 2 + k ** 2)


CASES = {
    "E (flat 1)": lambda l: np.ones_like(l),
    "Mitsuba D65 (grey <rgb>/<float> emitter)": d65,
    "0.5 grey x Mitsuba D65": lambda l: 0.5 * d65(l),
    "Cu:mitsuba R(0) x D65": lambda l: cu_r(l) * d65(l),
    "blackbody 3000 K (scaled to Y~1)": lambda l: colour.colorimetry.planck_law(l * 1e-9, 3000) * 1e-9 / 400.0,
    "diffuse_shadow sphere pairs x D65": lambda l: pl(l, np.array([400, 450, 500, 530, 560, 600, 650, 700.]),
                                                     np.array([.08, .12, .35, .62, .55, .30, .18, .15])) * d65(l),
}


def main():
    print(f"{'spectrum':42} {'Mitsuba linear sRGB':>30} {'prism linear sRGB':>30}  Y ratio  ΔE00")
    for name, L in CASES.items():
        a, b = mitsuba_rgb(L), prism_rgb(L)
        ya, yb = (M4_INV @ a)[1], (M4_INV @ b)[1]
        s = 1.0 / max(ya, yb)  # compare at Y <= 1 (the fixtures' range)
        print(f"{name:42} {np.array2string(a, precision=5):>30} {np.array2string(b, precision=5):>30}  "
              f"{ya / yb:.5f}  {de(a * s, b * s):.4f}")
    print("\nbreakdown for a flat spectrum E and for Mitsuba's D65 (ΔE00 of prism against Mitsuba's pipeline"
          " with only that ingredient of Mitsuba's kept):")
    for name in ["E (flat 1)", "Mitsuba D65 (grey <rgb>/<float> emitter)", "Cu:mitsuba R(0) x D65"]:
        L = CASES[name]
        b = prism_rgb(L)
        parts = {
            "1/106.7503 normalisation": mitsuba_parts(L, True, False, False),
            "6-digit matrix": mitsuba_parts(L, False, True, False),
            "5 nm CMF, continuous": mitsuba_parts(L, False, False, True),
        }
        y = (M4_INV @ b)[1]
        print(f"  {name:42} " + "  ".join(f"{k}: {de(v / y, b / y):.4f}" for k, v in parts.items()))
    # the zero extension of a Mitsuba spectrum given over 400-700 nm only, against holding its ends
    x, y = np.array([400, 450, 500, 530, 560, 600, 650, 700.]), np.array([.08, .12, .35, .62, .55, .30, .18, .15])
    z = prism_rgb(lambda l: pl(l, x, y, True) * d65(l))
    c = prism_rgb(lambda l: pl(l, x, y, False) * d65(l))
    print(f"zero vs clamped extension of the 400-700 nm sphere reflectance (prism pipeline): ΔE00 {de(z, c):.4f}")


def cu_palik_tail():
    """Mitsuba reads Cu_palik (309.95-826.53 nm) as zero outside: eta = k = 0 there, and its
    conductor Fresnel is then 1. prism's table holds its end values. Normal incidence, D65."""
    rows = [r.split(",") for r in open("spectra/metals/Cu_Palik1985-mitsuba.csv") if r[:1].isdigit()]
    t = np.array(rows, dtype=float)
    lam = L1.astype(float)
    n, k = np.interp(lam, t[:, 0], t[:, 1]), np.interp(lam, t[:, 0], t[:, 2])
    r = ((n - 1) ** 2 + k ** 2) / ((n + 1) ** 2 + k ** 2)
    r_zero = np.where(lam > t[-1, 0], 1.0, r)
    a = prism_rgb(lambda l: np.interp(l, lam, r_zero) * d65(l))
    b = prism_rgb(lambda l: np.interp(l, lam, r) * d65(l))
    print(f"Cu_palik beyond 826.53 nm, Mitsuba's zero (F = 1) vs held end values: ΔE00 {de(a, b):.2e}")


if __name__ == "__main__":
    cu_palik_tail()
    main()
