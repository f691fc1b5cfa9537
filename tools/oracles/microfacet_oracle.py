#!/usr/bin/env python3
"""Separately written f64 reference implementations of prism's microfacet models:
cook-torrance (every variant), torrance-sparrow, blinn, plastic, roughplastic.

Written from the papers (formulas in each function's docstring), not from prism's Rust code.
Writes tests/fixtures/brdf/oracle_microfacet.json; run from the repository root:
    python3 tools/oracles/microfacet_oracle.py
Only the standard library is used. Directions are rounded to float32 (what prism receives) and then
evaluated in double precision.
"""
import json
import math
import os
import struct
import sys

OUT = os.path.join("tests", "fixtures", "brdf", "oracle_microfacet.json")
PI = math.pi


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


# ---------------------------------------------------------------- Fresnel
def fresnel_dielectric(c, eta):
    """Unpolarised Fresnel, Cook & Torrance 1982 eq. (7): g^2 = eta^2 + c^2 - 1."""
    g2 = eta * eta + c * c - 1.0
    if g2 <= 0:
        return 1.0
    g = math.sqrt(g2)
    return 0.5 * ((g - c) / (g + c)) ** 2 * (1 + ((c * (g + c) - 1) / (c * (g - c) + 1)) ** 2)


def schlick(f0, c):
    return f0 + (1 - f0) * (1 - c) ** 5


# ---------------------------------------------------------------- distributions
def beckmann(h, au, av, normalised=True):
    """Walter 2007 eq. 25 (anisotropic): exp(-tan^2 theta (cos^2 phi/au^2 + sin^2 phi/av^2))/(pi au av cos^4)."""
    ct = h[2]
    if ct <= 0:
        return 0.0
    st2 = 1 - ct * ct
    tan2 = st2 / (ct * ct)
    if st2 > 0:
        cphi2, sphi2 = h[0] ** 2 / st2, h[1] ** 2 / st2
    else:
        cphi2, sphi2 = 1.0, 0.0
    e = tan2 * (cphi2 / au ** 2 + sphi2 / av ** 2)
    val = math.exp(-e) / (au * av * ct ** 4)
    return val / PI if normalised else val


def ggx(h, au, av, normalised=True):
    """Trowbridge-Reitz: au av / (pi (...)), written as 1/(pi au av cos^4 (1 + tan^2(...))^2)."""
    ct = h[2]
    if ct <= 0:
        return 0.0
    st2 = 1 - ct * ct
    tan2 = st2 / (ct * ct)
    if st2 > 0:
        cphi2, sphi2 = h[0] ** 2 / st2, h[1] ** 2 / st2
    else:
        cphi2, sphi2 = 1.0, 0.0
    val = 1.0 / (au * av * ct ** 4 * (1 + tan2 * (cphi2 / au ** 2 + sphi2 / av ** 2)) ** 2)
    return val / PI if normalised else val


def lam(kind, v, au, av, form):
    """Smith Lambda with the projected roughness alpha_o^2 = au^2 cos^2 phi + av^2 sin^2 phi."""
    ct = v[2]
    st2 = 1 - ct * ct
    if st2 <= 0:
        return 0.0
    cphi2, sphi2 = v[0] ** 2 / st2, v[1] ** 2 / st2
    ao = math.sqrt(au ** 2 * cphi2 + av ** 2 * sphi2)
    tan = math.sqrt(st2) / ct
    a = 1.0 / (ao * tan)
    if kind == "beckmann":
        if form == "exact":
            return 0.5 * (math.erf(a) - 1 + math.exp(-a * a) / (a * math.sqrt(PI)))
        g1 = 1.0 if a >= 1.6 else (3.535 * a + 2.181 * a * a) / (1 + 2.276 * a + 2.577 * a * a)
        return 1.0 / g1 - 1.0
    return (-1 + math.sqrt(1 + 1 / (a * a))) / 2


def dist_eval(p, h, normalised):
    if p["distribution"] == "mixture":
        return sum(w * beckmann(h, m, m, normalised) for w, m in p["mix"])
    f = beckmann if p["distribution"] == "beckmann" else ggx
    return f(h, p["au"], p["av"], normalised)


def dist_lambda(p, v):
    if p["distribution"] == "mixture":
        return sum(w * lam("beckmann", v, m, m, p["g1"]) for w, m in p["mix"])
    return lam(p["distribution"], v, p["au"], p["av"], p["g1"])


def masking(p, l, v, h):
    if p["masking"] == "v-cavity":
        nh, nv, nl, vh = h[2], v[2], l[2], dot(v, h)
        return min(1.0, 2 * nh * nv / vh, 2 * nh * nl / vh)
    ll, lv = dist_lambda(p, l), dist_lambda(p, v)
    if p["masking"] == "smith-separable":
        return 1 / (1 + ll) / (1 + lv)
    return 1 / (1 + ll + lv)


# ---------------------------------------------------------------- models
def cook_torrance(p, l, v):
    """R = s R_s + d R_d; R_s = F D G/(pi n.l n.v) [ct1982, unnormalised D] or F D G/(4 n.l n.v)."""
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    h = norm([a + b for a, b in zip(l, v)])
    c = dot(v, h)
    if p["fresnel"] == "dielectric":
        F = fresnel_dielectric(c, p["eta"])
    elif p["fresnel"] == "dielectric-f0":
        s = math.sqrt(p["f0"])
        F = fresnel_dielectric(c, (1 + s) / (1 - s))
    else:
        F = schlick(p["f0"], c)
    G = masking(p, l, v, h)
    if p["normalization"] == "ct1982":
        rs = F * dist_eval(p, h, False) * G / (PI * l[2] * v[2])
    else:
        rs = F * dist_eval(p, h, True) * G / (4 * l[2] * v[2])
    return p["s"] * rs + p["d"] * p["rd"] / PI


def ct_params(**kw):
    p = dict(distribution="beckmann", au=0.2, av=0.2, masking="v-cavity", g1="exact", normalization="ct1982",
             fresnel="dielectric", eta=1.5, f0=0.04, s=1.0, d=0.0, rd=0.5, mix=None)
    p.update(kw)
    return p


def ct_prism(p):
    """prism registry parameters for an oracle parameter set."""
    q = {"distribution": p["distribution"], "masking": p["masking"], "g1": p["g1"],
         "normalization": p["normalization"], "s": p["s"], "d": p["d"], "rd": p["rd"]}
    if p["distribution"] == "mixture":
        for j, (w, m) in enumerate(p["mix"]):
            q[f"w{j + 1}"], q[f"m{j + 1}"] = w, m
        for j in range(len(p["mix"]), 3):
            q[f"w{j + 1}"] = 0.0
    elif p["au"] == p["av"]:
        q["alpha"] = p["au"]
    else:
        q["alpha_u"], q["alpha_v"] = p["au"], p["av"]
    if p["fresnel"] == "dielectric":
        q["fresnel"], q["eta"] = "dielectric", p["eta"]
    elif p["fresnel"] == "dielectric-f0":
        q["fresnel"], q["f0"] = "dielectric", p["f0"]
    else:
        q["fresnel"], q["f0"] = "schlick", p["f0"]
    return q


# ---------------------------------------------------------------- plastic / roughplastic
def g1_rational_or_ggx(kind, v, a):
    """Mitsuba's G1: rational Beckmann fit, exact GGX; v may point downward (|z| is used)."""
    st2 = v[0] ** 2 + v[1] ** 2
    if st2 == 0:
        return 1.0
    A = abs(v[2]) / (a * math.sqrt(st2))
    if kind == "beckmann":
        return 1.0 if A >= 1.6 else (3.535 * A + 2.181 * A * A) / (1 + 2.276 * A + 2.577 * A * A)
    return 2 * A / (A + math.sqrt(A * A + 1))


def fresnel_exact(c, eta):
    s2 = (1 - c * c) / eta ** 2
    if s2 >= 1:
        return 1.0, 0.0
    ct = math.sqrt(1 - s2)
    rs = (c - eta * ct) / (c + eta * ct)
    rp = (eta * c - ct) / (eta * c + ct)
    return 0.5 * (rs * rs + rp * rp), ct


def gl(n):
    """Gauss-Legendre nodes on [-1, 1] by Newton iteration."""
    xs, ws = [], []
    for i in range(n):
        z = math.cos(PI * (i + 0.75) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, z
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * z * p1 - (k - 1) * p0) / k
            dp = n * (z * p1 - p0) / (z * z - 1)
            dz = p1 / dp
            z -= dz
            if abs(dz) < 1e-15:
                break
        xs.append(z)
        ws.append(2 / ((1 - z * z) * dp * dp))
    return xs, ws


GL = gl(72)


def interface_integral(kind, a, mu, eta, reflect):
    """Integral over microfacet normals of the visible-normal density G1(wi) max(0, wi.m) D(m)/mu times
    (1-F) G1(refracted) [transmission] or F G1(reflected) [reflection], in (theta_m, phi_m), split at
    the kinks: wi.m = 0, the critical angle, the reflected direction's horizon."""
    xs, ws = GL
    wi = [math.sqrt(max(0.0, 1 - mu * mu)), 0.0, mu]
    g1i = g1_rational_or_ggx(kind, wi, a)
    dfun = beckmann if kind == "beckmann" else ggx
    cc = math.sqrt(1 - eta * eta) if eta < 1 else None
    tot = 0.0
    for p0, p1 in [(0, PI / 2), (PI / 2, PI)]:
        for xp, wp in zip(xs, ws):
            phi = p0 + (xp + 1) / 2 * (p1 - p0)
            wphi = wp / 2 * (p1 - p0)
            A, B = wi[0] * math.cos(phi), mu
            R = math.hypot(A, B)
            th0 = math.atan2(A, B)
            tmax = min(PI / 2, th0 + PI / 2)
            brk = [0.0, tmax]
            if cc is not None and cc < R:
                brk += [th0 - math.acos(cc / R), th0 + math.acos(cc / R)]
            if reflect:
                q = mu / R - math.cos(th0)
                if abs(q) < 1:
                    brk += [(th0 - math.acos(q)) / 2, (th0 + math.acos(q)) / 2]
            brk = sorted(set(t for t in brk if 0 <= t <= tmax))
            for t0, t1 in zip(brk[:-1], brk[1:]):
                for xt, wt in zip(xs, ws):
                    # theta = t0 + (t1 - t0) * s^... : plain mapping in u = atan(tan(theta)/a)
                    u0 = math.atan(math.tan(t0) / a)
                    u1 = PI / 2 if t1 >= PI / 2 - 1e-15 else math.atan(math.tan(t1) / a)
                    u = u0 + (xt + 1) / 2 * (u1 - u0)
                    wu = wt / 2 * (u1 - u0)
                    theta = math.atan(a * math.tan(u))
                    dth = a / (math.cos(u) ** 2 * (1 + (a * math.tan(u)) ** 2))
                    m = [math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)]
                    wim = dot(wi, m)
                    if wim <= 0:
                        continue
                    vis = dfun(m, a, a) * g1i * wim / mu
                    F, ct = fresnel_exact(wim, eta)
                    if reflect:
                        wr = [2 * wim * mc - w for mc, w in zip(m, wi)]
                        x = F * g1_rational_or_ggx(kind, wr, a) if wr[2] > 0 else 0.0
                    else:
                        if F >= 1.0:
                            x = 0.0
                        else:
                            e = 1 / eta
                            wt_ = [-e * w + (e * wim - ct) * mc for w, mc in zip(wi, m)]
                            x = (1 - F) * g1_rational_or_ggx(kind, wt_, a) if wt_[2] < 0 else 0.0
                    tot += 2 * wphi * wu * vis * x * math.sin(theta) * dth
    return tot


class RoughPlasticOracle:
    """Mitsuba 3 roughplastic: k_s F D G/(4 cos cos) + rho' T(mu_i) T(mu_o)/(pi eta^2), T tabulated at
    64 nodes and interpolated linearly, R_int = 2 mean_k R(mu_k) mu_k (Mitsuba's rule)."""

    def __init__(self, kind, alpha, eta, rho, ks, nonlinear):
        self.kind, self.a, self.eta, self.rho, self.ks, self.nl = kind, alpha, eta, rho, ks, nonlinear
        mus = [max(1e-6, k / 63) for k in range(64)]
        self.t = [interface_integral(kind, alpha, m, eta, False) for m in mus]
        self.rint = 2 * sum(interface_integral(kind, alpha, m, 1 / eta, True) * m for m in mus) / 64

    def T(self, mu):
        x = mu * 63
        i = min(int(x), 62)
        w = x - i
        return (1 - w) * self.t[i] + w * self.t[i + 1]

    def __call__(self, _p, l, v):
        if l[2] <= 0 or v[2] <= 0:
            return 0.0
        h = norm([x + y for x, y in zip(l, v)])
        dfun = beckmann if self.kind == "beckmann" else ggx
        G = g1_rational_or_ggx(self.kind, l, self.a) * g1_rational_or_ggx(self.kind, v, self.a)
        F, _ = fresnel_exact(dot(v, h), self.eta)
        spec = self.ks * F * dfun(h, self.a, self.a) * G / (4 * l[2] * v[2])
        rho = self.rho / (1 - (self.rho * self.rint if self.nl else self.rint))
        return spec + rho * self.T(l[2]) * self.T(v[2]) / (PI * self.eta ** 2)


def plastic(p, l, v):
    """Mitsuba 3 plastic, non-delta part: rho' (1-F_i)(1-F_o)/(pi eta^2), F_dr by Egan-Hilgeman at 1/eta."""
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    eta = p["eta"]
    e = 1 / eta
    fdr = 0.0636 / e + e * (e * -1.4399 + 0.7099) + 0.6681
    rho = p["rho"] / (1 - (p["rho"] * fdr if p["nl"] else fdr))
    return rho * (1 - fresnel_exact(l[2], eta)[0]) * (1 - fresnel_exact(v[2], eta)[0]) / (PI * eta * eta)


# ---------------------------------------------------------------- Torrance-Sparrow 1967, Blinn 1977
def vgroove(l, v, h):
    nh, nv, nl, vh = h[2], v[2], l[2], dot(v, h)
    return min(1.0, 2 * nh * nv / vh, 2 * nh * nl / vh)


def ts_b(c):
    """b with 2 pi b Int_0^{pi/2} exp(-(c alpha_deg)^2) cos(alpha) sin(alpha) d alpha = 1 (adaptive Simpson)."""
    def f(a):
        return math.exp(-(c * math.degrees(a)) ** 2) * math.cos(a) * math.sin(a)

    def simpson(a, b, fa, fm, fb, whole, depth):
        m = (a + b) / 2
        lm, rm = (a + m) / 2, (m + b) / 2
        flm, frm = f(lm), f(rm)
        left = (m - a) / 6 * (fa + 4 * flm + fm)
        right = (b - m) / 6 * (fm + 4 * frm + fb)
        if depth > 40 or abs(left + right - whole) < 1e-15:
            return left + right + (left + right - whole) / 15
        return simpson(a, m, fa, flm, fm, left, depth + 1) + simpson(m, b, fm, frm, fb, right, depth + 1)

    total = 0.0
    edges = [0.0] + [min(PI / 2, k / c * PI / 180) for k in (0.5, 1, 2, 4, 8)] + [PI / 2]
    for a, b in zip(edges[:-1], edges[1:]):
        if b > a:
            fa, fm, fb = f(a), f((a + b) / 2), f(b)
            total += simpson(a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), 0)
    return 1 / (2 * PI * total)


def torrance_sparrow(p, l, v):
    """f = ks F(theta_d) G P(alpha) / (4 cos_i cos_o) + rd/pi, P = b exp(-(c alpha_deg)^2)."""
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    h = norm([a + b for a, b in zip(l, v)])
    alpha = math.degrees(math.acos(min(1.0, h[2])))
    P = p["b"] * math.exp(-(p["c"] * alpha) ** 2)
    F = fresnel_dielectric(dot(v, h), p["eta"])
    return p["ks"] * F * vgroove(l, v, h) * P / (4 * l[2] * v[2]) + p["rd"] / PI


def blinn(p, l, v):
    """Blinn 1977: ks D3 G F / (N.L N.E) [blinn1977] or / (4 pi c3^2 N.L N.E) [normalized]."""
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    h = norm([a + b for a, b in zip(l, v)])
    c2 = p["c3"] ** 2
    d3 = (c2 / (h[2] ** 2 * (c2 - 1) + 1)) ** 2
    F = fresnel_dielectric(dot(v, h), p["eta"])
    k = 4 * PI * c2 if p["normalization"] == "normalized" else 1.0
    return p["ks"] * d3 * vgroove(l, v, h) * F / (k * l[2] * v[2]) + p["rd"] / PI


# ---------------------------------------------------------------- direction pairs
def pairs(n, seed):
    """Deterministic pseudo-random pairs (LCG), plus fixed mirror / grazing configurations."""
    state = seed
    out = []

    def u():
        nonlocal state
        state = (state * 6364136223846793005 + 1442695040888963407) % 2 ** 64
        return (state >> 11) / 2.0 ** 53

    def d(theta, phi):
        return [f32(math.sin(theta) * math.cos(phi)), f32(math.sin(theta) * math.sin(phi)), f32(math.cos(theta))]

    fixed = [(30, 0, 30, 180), (60, 0, 60, 180), (85, 10, 85, 190), (0, 0, 45, 0), (89, 0, 10, 180)]
    for ti, pi, to, po in fixed:
        out.append((d(math.radians(ti), math.radians(pi)), d(math.radians(to), math.radians(po))))
    while len(out) < n:
        ti, to = math.acos(u()), math.acos(u())
        pi, po = 2 * PI * u(), 2 * PI * u()
        if u() < 0.4:  # near the mirror direction
            to, po = ti + 0.3 * (u() - 0.5), pi + PI + 0.3 * (u() - 0.5)
            to = min(abs(to), 1.55)
        out.append((d(ti, pi), d(to, po)))
    return out


def rows(fn, p, prs):
    res = []
    for wi, wo in prs:
        l, v = norm(wi), norm(wo)
        res.append({"wi": wi, "wo": wo, "f": fn(p, l, v)})
    return res


def main():
    cases = []
    prs = pairs(40, 7)
    ct_sets = {
        "ct-paper-beckmann": ct_params(),
        "ct-paper-ggx": ct_params(distribution="ggx", au=0.3, av=0.3),
        "ct-paper-mixture": ct_params(distribution="mixture", mix=[(0.4, 0.4), (0.6, 0.2)]),
        "ct-paper-mixture3-smith": ct_params(distribution="mixture", mix=[(0.2, 0.5), (0.5, 0.15), (0.3, 0.05)],
                                             masking="smith-correlated"),
        "ct-f0-copper-like": ct_params(fresnel="dielectric-f0", f0=0.6, s=0.8, d=0.2, rd=0.3),
        "ct-walter-beckmann-sep-exact": ct_params(normalization="walter2007", masking="smith-separable"),
        "ct-walter-beckmann-cor-rational": ct_params(normalization="walter2007", masking="smith-correlated",
                                                     g1="mitsuba-rational", au=0.5, av=0.5),
        "ct-walter-ggx-cor-aniso": ct_params(normalization="walter2007", distribution="ggx", au=0.08, av=0.35,
                                             masking="smith-correlated"),
        "ct-walter-beckmann-aniso-schlick": ct_params(normalization="walter2007", au=0.4, av=0.1,
                                                      masking="smith-separable", fresnel="schlick", f0=0.3),
        "ct-walter-ggx-vcavity-eta0.7": ct_params(normalization="walter2007", distribution="ggx", au=0.2, av=0.2,
                                                  eta=0.7),
        "ct-walter-ggx-tiny-alpha": ct_params(normalization="walter2007", distribution="ggx", au=0.002, av=0.002,
                                              masking="smith-correlated"),
    }
    for name, p in ct_sets.items():
        cases.append({"name": name, "model": "cook-torrance", "params": ct_prism(p), "pairs": rows(cook_torrance, p, prs)})
    for kind, alpha, rho, ks, nl, ior in [("beckmann", 0.1, 0.6, 1.0, False, 1.49), ("beckmann", 0.6, 0.6, 0.0, False, 1.49),
                                          ("ggx", 0.3, 0.5, 1.0, True, 1.49), ("ggx", 0.02, 0.8, 0.5, False, 1.7)]:
        eta = ior / 1.000277
        orc = RoughPlasticOracle(kind, alpha, eta, rho, ks, nl)
        cases.append({"name": f"roughplastic-{kind}-{alpha}-rho{rho}-ks{ks}-nl{int(nl)}", "model": "roughplastic",
                      "params": {"distribution": kind, "alpha": alpha, "diffuse_reflectance": rho,
                                 "specular_reflectance": ks, "nonlinear": nl, "int_ior": ior},
                      "r_int": orc.rint, "pairs": rows(orc, None, prs)})
    for rho, nl, ior in [(0.5, False, 1.49), (0.9, True, 1.6)]:
        p = {"eta": ior / 1.000277, "rho": rho, "nl": nl}
        cases.append({"name": f"plastic-rho{rho}-nl{int(nl)}", "model": "plastic",
                      "params": {"diffuse_reflectance": rho, "nonlinear": nl, "int_ior": ior},
                      "pairs": rows(plastic, p, prs)})
    for c, eta, ks, rd in [(0.05, 1.5, 1.0, 0.0), (0.02, 1.33, 0.7, 0.3), (0.5, 2.0, 1.0, 0.0)]:
        p = {"c": c, "eta": eta, "ks": ks, "rd": rd, "b": ts_b(c)}
        cases.append({"name": f"torrance-sparrow-c{c}-eta{eta}", "model": "torrance-sparrow",
                      "params": {"c": c, "eta": eta, "ks": ks, "rd": rd}, "b": p["b"],
                      "pairs": rows(torrance_sparrow, p, prs)})
    for c3, normalization, eta, ks, rd in [(0.3, "blinn1977", 1.5, 1.0, 0.0), (0.1, "normalized", 1.5, 0.8, 0.2),
                                           (0.8, "normalized", 3.0, 1.0, 0.0), (0.02, "blinn1977", 1.2, 1.0, 0.1)]:
        p = {"c3": c3, "normalization": normalization, "eta": eta, "ks": ks, "rd": rd}
        cases.append({"name": f"blinn-{c3}-{normalization}", "model": "blinn", "params": p,
                      "pairs": rows(blinn, p, prs)})
    doc = {"generator": "tools/oracles/microfacet_oracle.py", "cases": cases}
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
    print(f"wrote {OUT}: {len(cases)} cases", file=sys.stderr)


if __name__ == "__main__":
    main()
