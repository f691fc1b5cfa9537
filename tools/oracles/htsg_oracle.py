#!/usr/bin/env python3
"""Independent mpmath oracle for prism's `htsg` BRDF (He, Torrance, Sillion, Greenberg 1991).

Written from the paper's equations (and the errata's exp(-c^2) in Eq. 25), not from prism's
Rust: every quantity at mp.dps = 34 digits.

  k_i = -w_i (propagation toward the surface), k_r = w_o, n = z, lambda, sigma0, tau in um
  rho_dd = |F(theta')|^2 G S D / (pi cos_i cos_r)                          (Eq. 71)
    cos theta' = sqrt((1 + w_i.w_o)/2)
    F: unpolarised reflectance (|r_s|^2 + |r_p|^2)/2 from complex Snell, eta = n + ik
    G = (v.v/v_z)^2 [(s_r.k_i)^2 + (p_r.k_i)^2][(s_i.k_r)^2 + (p_i.k_r)^2] / |k_i x k_r|^4  (Eq. 76)
        s = k x n/|k x n|, p = s x k, v = k_r - k_i; where this is 0/0 (retro-reflection,
        normal incidence) its limit is taken as the mean of two opposite 1e-15 rad tilts
    S = S(theta_i) S(theta_r), S(t) = (1 - erfc(c)/2)/(Lambda + 1),
        Lambda = (exp(-c^2)/(sqrt(pi) c) - erfc(c))/2, c = tau cot(t)/(2 sigma0)     (Eqs. 24-25)
    D = (pi^2 tau^2/(4 lambda^2)) sum_{m>=1} g^m e^{-g}/(m! m) exp(-tau^2 v_xy^2/(4m)) (Eq. 78)
        with the wave vectors v = (2 pi/lambda)(k_r - k_i) (Westin's reading)
        summed directly from m = 1 until past the largest term and below 1e-40 of the sum
    g = [(2 pi sigma/lambda)(cos_i + cos_r)]^2                                       (Eq. 79)
    sigma = sigma0 / sqrt(1 + z0^2/sigma0^2), z0 the root of                         (Eqs. 80-83)
        sqrt(pi/2) z0 = (sigma0/4)(K_i + K_r) exp(-z0^2/(2 sigma0^2)),
        K = tan(t) erfc(tau/(2 sigma0 tan t))    (bisection to 1e-30)
  rho_ud = a/pi;  f = rho_dd + rho_ud (what prism's eval returns)
  rho_s = |F(theta_i)|^2 exp(-g(theta_i, theta_i)) S(theta_i)^2  (the specular delta's reflectance)
  f_peak = max of rho_dd over theta_o in the plane of incidence (forward half), per case.

n, k: the bundled tables spectra/metals/{Al_Rakic1995,Cu_JohnsonChristy1972}.csv, linear in
wavelength between rows (as src/spectrum/metals.rs documents), held at the end values.
Directions are rounded to float32 (what prism evaluates), written as those values, and
renormalised here. Output: tests/fixtures/brdf/oracle_htsg.json.

Run: python3 tools/oracles/htsg_oracle.py   (about a minute or two)
"""
import json
import math
import os
import random
import struct

import mpmath as mp

mp.mp.dps = 34
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
OUT = os.path.join(ROOT, "tests", "fixtures", "brdf", "oracle_htsg.json")
METAL_FILES = {"Al": "Al_Rakic1995.csv", "Cu": "Cu_JohnsonChristy1972.csv"}


def read_metal(metal):
    rows = []
    with open(os.path.join(ROOT, "spectra", "metals", METAL_FILES[metal])) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("wavelength"):
                continue
            l, n, k = line.split(",")
            rows.append((mp.mpf(l), mp.mpf(n), mp.mpf(k)))
    rows.sort()
    return rows


TABLES = {m: read_metal(m) for m in METAL_FILES}


def nk(metal, lam_nm):
    t = TABLES[metal]
    lam = mp.mpf(lam_nm)
    if lam <= t[0][0]:
        return t[0][1], t[0][2]
    if lam >= t[-1][0]:
        return t[-1][1], t[-1][2]
    lo, hi = 0, len(t) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if t[mid][0] <= lam:
            lo = mid
        else:
            hi = mid
    (l0, n0, k0), (l1, n1, k1) = t[lo], t[hi]
    w = (lam - l0) / (l1 - l0)
    return n0 + (n1 - n0) * w, k0 + (k1 - k0) * w


def fresnel(metal, cos_t, lam_nm):
    n, k = nk(metal, lam_nm)
    eta = mp.mpc(n, k)
    c = mp.mpf(cos_t)
    sin2_t = (1 - c * c) / (eta * eta)
    cos_tr = mp.sqrt(1 - sin2_t)
    rs = (c - eta * cos_tr) / (c + eta * cos_tr)
    rp = (eta * c - cos_tr) / (eta * c + cos_tr)
    return (abs(rs) ** 2 + abs(rp) ** 2) / 2


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def f32dir(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return [f32(math.sin(t) * math.cos(p)), f32(math.sin(t) * math.sin(p)), f32(math.cos(t))]


def mpvec(v):
    v = [mp.mpf(x) for x in v]
    n = mp.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return mp.sqrt(dot(a, a))


def unitv(a):
    n = norm(a)
    return [x / n for x in a]


def tilt(w, eps, sign):
    """w rotated by eps about an axis normal to w (in the plane of w and z, or x at the pole)."""
    ax = cross(w, [0, 0, 1]) if abs(w[2]) < 1 - mp.mpf("1e-20") else [mp.mpf(0), mp.mpf(1), mp.mpf(0)]
    ax = unitv(ax)
    t = unitv(cross(ax, w))
    return unitv([w[i] * mp.cos(eps) + sign * t[i] * mp.sin(eps) for i in range(3)])


def g_factor_literal(wi, wo):
    n = [mp.mpf(0), mp.mpf(0), mp.mpf(1)]
    ki = [-x for x in wi]
    kr = wo
    s_i = unitv(cross(ki, n))
    p_i = cross(s_i, ki)
    s_r = unitv(cross(kr, n))
    p_r = cross(s_r, kr)
    v = [kr[j] - ki[j] for j in range(3)]
    a = (dot(v, v) / v[2]) ** 2
    b1 = dot(s_r, ki) ** 2 + dot(p_r, ki) ** 2
    b2 = dot(s_i, kr) ** 2 + dot(p_i, kr) ** 2
    return a * b1 * b2 / norm(cross(ki, kr)) ** 4


def g_factor(wi, wo):
    eps = mp.mpf("1e-15")
    singular = (
        norm(cross(wi, wo)) < mp.mpf("1e-12")
        or math.hypot(float(wi[0]), float(wi[1])) < 1e-12
        or math.hypot(float(wo[0]), float(wo[1])) < 1e-12
    )
    if not singular:
        return g_factor_literal(wi, wo)
    # limit: mean of the two opposite tilts of both directions (error O(eps^2))
    vals = []
    for s in (1, -1):
        vals.append(g_factor_literal(tilt(wi, eps, s), tilt(wo, 2 * eps, s)))
    return (vals[0] + vals[1]) / 2


def shadow(w, sigma0, tau):
    cos_t = w[2]
    sin_t = mp.sqrt(w[0] ** 2 + w[1] ** 2)
    if sin_t == 0:
        return mp.mpf(1)
    c = tau * (cos_t / sin_t) / (2 * sigma0)
    lam = (mp.exp(-c * c) / (mp.sqrt(mp.pi) * c) - mp.erfc(c)) / 2
    return (1 - mp.erfc(c) / 2) / (lam + 1)


def k_of(w, sigma0, tau):
    sin_t = mp.sqrt(w[0] ** 2 + w[1] ** 2)
    if sin_t == 0:
        return mp.mpf(0)
    tan_t = sin_t / w[2]
    return tan_t * mp.erfc(tau / (2 * sigma0 * tan_t))


def eff_sigma(wi, wo, sigma0, tau):
    kk = k_of(wi, sigma0, tau) + k_of(wo, sigma0, tau)
    if kk == 0:
        return sigma0

    def h(z):
        return mp.sqrt(mp.pi / 2) * z - sigma0 / 4 * kk * mp.exp(-z * z / (2 * sigma0 * sigma0))

    lo, hi = mp.mpf(0), sigma0
    while h(hi) < 0:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        if h(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo < mp.mpf("1e-30") * hi:
            break
    z0 = (lo + hi) / 2
    return sigma0 / mp.sqrt(1 + z0 * z0 / (sigma0 * sigma0))


def d_series(g, a_exp):
    """sum_{m>=1} g^m e^-g/(m! m) e^{-a/m}, directly from m = 1."""
    if g == 0:
        return mp.mpf(0), 0
    total = mp.mpf(0)
    best = mp.mpf(0)
    m = 0
    lng = mp.log(g)
    while True:
        m += 1
        t = mp.exp(m * lng - g - mp.loggamma(m + 1) - mp.log(m) - a_exp / m)
        total += t
        if t > best:
            best = t
        elif m > 5 and t < mp.mpf("1e-40") * total:
            return total, m
        if m > 200000:
            raise RuntimeError("series did not converge")


def rho_dd_parts(p, wi, wo, lam_nm):
    sigma0, tau = mp.mpf(p["sigma0_um"]), mp.mpf(p["tau_um"])
    lam = mp.mpf(lam_nm) / 1000
    ci, co = wi[2], wo[2]
    sigma = eff_sigma(wi, wo, sigma0, tau)
    g = (2 * mp.pi * sigma / lam * (ci + co)) ** 2
    kw = 2 * mp.pi / lam
    vxy2 = kw ** 2 * ((wo[0] + wi[0]) ** 2 + (wo[1] + wi[1]) ** 2)
    s, _ = d_series(g, tau * tau * vxy2 / 4)
    d = mp.pi ** 2 * tau ** 2 / (4 * lam ** 2) * s
    cos_h = mp.sqrt((1 + dot(wi, wo)) / 2)
    f = fresnel(p["metal"], cos_h, lam_nm)
    gg = g_factor(wi, wo)
    sh = shadow(wi, sigma0, tau) * shadow(wo, sigma0, tau)
    return f * gg * sh * d / (mp.pi * ci * co), g


def rho_s(p, wi, lam_nm):
    sigma0, tau = mp.mpf(p["sigma0_um"]), mp.mpf(p["tau_um"])
    lam = mp.mpf(lam_nm) / 1000
    wm = [-wi[0], -wi[1], wi[2]]
    sigma = eff_sigma(wi, wm, sigma0, tau)
    g = (2 * mp.pi * sigma / lam * 2 * wi[2]) ** 2
    return fresnel(p["metal"], wi[2], lam_nm) * mp.exp(-g) * shadow(wi, sigma0, tau) ** 2


def f_peak(p, theta_i, phi_i, lam_nm):
    """max of rho_dd over theta_o on the forward side of the plane of incidence."""
    wi = mpvec(f32dir(theta_i, phi_i))
    po = phi_i + 180.0
    saved = mp.mp.dps
    mp.mp.dps = 20

    def val(t):
        return rho_dd_parts(p, wi, mpvec(f32dir(t, po)), lam_nm)[0]

    grid = sorted(set([0.0] + [2.0 * i for i in range(1, 45)] + [89.9, theta_i]))
    vals = [(val(t), t) for t in grid]
    best_v, best_t = max(vals)
    i = grid.index(best_t)
    lo, hi = grid[max(0, i - 1)], grid[min(len(grid) - 1, i + 1)]
    gr = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - gr * (b - a), a + gr * (b - a)
    fc, fd = val(c), val(d)
    for _ in range(40):
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - gr * (b - a)
            fc = val(c)
        else:
            a, c, fc = c, d, fd
            d = a + gr * (b - a)
            fd = val(d)
    mp.mp.dps = saved
    return float(max(best_v, fc, fd))


def quick_g(sigma0, tau, theta_i, lam_nm):
    """float estimate of g at the specular direction (for choosing configurations)."""
    t = math.radians(theta_i)
    c, s = math.cos(t), math.sin(t)
    kk = 0.0 if s == 0 else 2 * (s / c) * math.erfc(tau / (2 * sigma0 * (s / c)))
    f0 = kk / math.sqrt(8 * math.pi)
    x = 0.0
    if f0 > 0:
        lo, hi = 0.0, max(1.0, f0)
        for _ in range(200):
            mid = (lo + hi) / 2
            if mid * math.exp(min(mid * mid / 2, 700)) < f0:
                lo = mid
            else:
                hi = mid
        x = lo
    sigma = sigma0 / math.sqrt(1 + x * x)
    return (2 * math.pi * sigma / (lam_nm / 1000) * 2 * c) ** 2


def configs(rng):
    """Configurations covering every decade of g in [1e-6, 1e3] (plus a few below)."""
    out = []
    want = {d: 6 for d in range(-6, 3)}
    want[-8] = 2
    want[-7] = 2
    tries = 0
    while any(v > 0 for v in want.values()) and tries < 200000:
        tries += 1
        metal = rng.choice(["Al", "Cu"])
        sigma0 = 10 ** rng.uniform(-3, 0)
        tau = 10 ** rng.uniform(-1, math.log10(20))
        lam = rng.uniform(360, 830)
        theta_i = rng.choice([rng.uniform(0, 89.9), rng.uniform(60, 89.9), 0.0, 89.9, rng.uniform(0, 30)])
        g = quick_g(sigma0, tau, theta_i, lam)
        if g <= 0:
            continue
        d = math.floor(math.log10(g))
        if want.get(d, 0) > 0:
            want[d] -= 1
            out.append(
                {
                    "metal": metal,
                    "sigma0_um": round(sigma0, 6),
                    "tau_um": round(tau, 5),
                    "lambda_nm": round(lam, 2),
                    "theta_i": round(theta_i, 3),
                    "phi_i": round(rng.uniform(0, 360), 2),
                    "albedo": rng.choice([0.0, 0.0, 0.0, 0.25]),
                }
            )
    return out


def outgoing(rng, cf):
    ti, pi = cf["theta_i"], cf["phi_i"]
    lam_um = cf["lambda_nm"] / 1000
    # angular lobe width ~ lambda/(pi tau) (rad) in degrees, at least 0.01 deg
    w = max(0.01, math.degrees(lam_um / (math.pi * cf["tau_um"])))
    dirs = [
        (ti, pi + 180.0),  # mirror
        (min(89.9, ti + w), pi + 180.0),
        (max(0.0, ti - 3 * w), pi + 180.0 + 2 * w),
        (ti, pi),  # retro-reflection
        (89.9, pi + 180.0),  # grazing forward
        (0.0, 0.0),  # normal
        (rng.uniform(0, 89.9), rng.uniform(0, 360)),
        (rng.uniform(0, 89.9), rng.uniform(0, 360)),
    ]
    return dirs


def main():
    rng = random.Random(20261217)
    cases = []
    cfs = configs(rng)
    for ci, cf in enumerate(cfs):
        p = {"sigma0_um": cf["sigma0_um"], "tau_um": cf["tau_um"], "diffuse_albedo": cf["albedo"], "metal": cf["metal"]}
        peak = f_peak(p, cf["theta_i"], cf["phi_i"], cf["lambda_nm"])
        wi32 = f32dir(cf["theta_i"], cf["phi_i"])
        wi = mpvec(wi32)
        rs = float(rho_s(p, wi, cf["lambda_nm"]))
        for to, po in outgoing(rng, cf):
            wo32 = f32dir(to, po)
            wo = mpvec(wo32)
            if wo[2] <= 0:
                continue
            dd, g = rho_dd_parts(p, wi, wo, cf["lambda_nm"])
            f = dd + mp.mpf(cf["albedo"]) / mp.pi
            cases.append(
                {
                    "model": "htsg",
                    "params": p,
                    "wi": wi32,
                    "wo": wo32,
                    "lambda_nm": cf["lambda_nm"],
                    "f": float(f),
                    "rho_dd": float(dd),
                    "g": float(g),
                    "f_peak": peak,
                    "rho_s": rs,
                    "config": ci,
                }
            )
        print(f"config {ci + 1}/{len(cfs)} g~{quick_g(cf['sigma0_um'], cf['tau_um'], cf['theta_i'], cf['lambda_nm']):.3g} peak {peak:.4g}", flush=True)
    doc = {
        "source": "tools/oracles/htsg_oracle.py (mpmath, 34 digits, direct summation from m = 1)",
        "tolerance": "|f - f_ref| <= 1e-4 max(f_ref, 1e-6 f_peak)",
        "cases": cases,
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print(f"wrote {OUT}: {len(cases)} cases")


if __name__ == "__main__":
    main()
