"""Shared plumbing of the plain-Python oracles (no model formulas here): f32-rounded
directions, piecewise-linear spectra held constant outside their knots, and the fixture
format of tests/fixtures/brdf/oracle_<model>.json."""
import json
import math
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fixtures", "brdf")
LAMBDAS = [300.0, 380.0, 450.0, 550.0, 633.0, 700.0, 830.0, 1000.0]


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def f32dir(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return [f32(math.sin(t) * math.cos(p)), f32(math.sin(t) * math.sin(p)), f32(math.cos(t))]


def rotate_towards(w, eps, psi):
    """w rotated by eps radians towards azimuth psi about w (f64), then rounded to f32."""
    n = math.sqrt(sum(c * c for c in w))
    w = [c / n for c in w]
    a = [0.0, 0.0, 1.0] if abs(w[2]) < 0.9 else [1.0, 0.0, 0.0]
    t1 = [w[1] * a[2] - w[2] * a[1], w[2] * a[0] - w[0] * a[2], w[0] * a[1] - w[1] * a[0]]
    m = math.sqrt(sum(c * c for c in t1))
    t1 = [c / m for c in t1]
    t2 = [w[1] * t1[2] - w[2] * t1[1], w[2] * t1[0] - w[0] * t1[2], w[0] * t1[1] - w[1] * t1[0]]
    return [f32(w[i] * math.cos(eps) + (t1[i] * math.cos(psi) + t2[i] * math.sin(psi)) * math.sin(eps))
            for i in range(3)]


def spec(value, lam):
    """A number, or {"lambda": [...], "values": [...]} linear between knots, clamped outside."""
    if not isinstance(value, dict):
        return float(value)
    xs, ys = value["lambda"], value["values"]
    if lam <= xs[0]:
        return ys[0]
    if lam >= xs[-1]:
        return ys[-1]
    for i in range(1, len(xs)):
        if lam < xs[i]:
            t = (lam - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + (ys[i] - ys[i - 1]) * t
    return ys[-1]


def pairs_generic():
    out = []
    for ti, pi, to, po in [
        (0, 0, 0, 0), (30, 0, 30, 180), (30, 0, 45, 170), (60, 20, 10, 250), (75, 100, 75, 280),
        (89.9, 0, 89.9, 180), (89.9, 0, 20, 90), (5, 300, 85, 20), (45, 45, 45, 45), (20, 0, 120, 0),
        (100, 0, 30, 180), (50, 10, 52, 191), (85, 0, 86, 181), (40, 90, 40, 270), (60, 45, 60, 225),
    ]:
        out.append((f32dir(ti, pi), f32dir(to, po)))
    return out


def pairs_peaky(eps_list):
    out = []
    for ti, pi in [(0.0, 0.0), (30.0, 10.0), (70.0, 200.0), (89.0, 45.0)]:
        wi = f32dir(ti, pi)
        m = [-wi[0], -wi[1], wi[2]]
        for k, eps in enumerate(eps_list):
            out.append((wi, rotate_towards(m, eps, 0.7 + 1.3 * k)))
    return out


def cases_for(model, param_sets, fn):
    cases, k = [], 0
    for params, pairs in param_sets:
        for wi, wo in pairs:
            lam = LAMBDAS[k % len(LAMBDAS)]
            k += 1
            cases.append({"model": model, "params": params, "wi": wi, "wo": wo, "lambda_nm": lam,
                          "f": float(fn(params, wi, wo, lam))})
    return cases


def write(model, cases, generator):
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, f"oracle_{model}.json")
    with open(path, "w") as fh:
        json.dump({"generator": generator, "model": model, "cases": cases}, fh, indent=1)
        fh.write("\n")
    print(f"{os.path.normpath(path)}: {len(cases)} cases")
