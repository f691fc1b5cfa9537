#!/usr/bin/env python3
"""Independent f64 oracle for prism's planetary models: lommel-seeliger and hapke, plus the
exact Ambartsumian-Chandrasekhar H-function of isotropic scattering.

Plain Python (math only), written from the papers' formulas without prism's Rust code paths:

  lommel-seeliger  f = w / (4 pi (mu0 + mu))
  hapke (IMSA, Hapke 2002 Eq. 1, smooth surface)
                   f = w/(4 pi) [p(g)(1 + B(g)) + H(mu0) H(mu) - 1] / (mu0 + mu)
                   g = acos(wi . wo) (phase angle, 0 = backscatter)
                   B(g) = B0 / (1 + tan(g/2)/h)
                   hg1: p = (1 - xi^2)/(1 + 2 xi cos g + xi^2)^1.5      (xi > 0 forward)
                   hg2: p = (1+c)/2 (1-b^2)/(1 - 2b cos g + b^2)^1.5
                          + (1-c)/2 (1-b^2)/(1 + 2b cos g + b^2)^1.5    (c > 0 backward)
                   hapke1981: H(x) = (1 + 2x)/(1 + 2 gamma x), gamma = sqrt(1 - w)
                   hapke2002: H(x) = 1/(1 - w x (r0 + (1 - 2 r0 x)/2 ln((1+x)/x))),
                              r0 = (1 - gamma)/(1 + gamma)

Exact H (Chandrasekhar, Radiative Transfer, 1950, ch. V, Eq. 27 in the form
1/H(mu) = sqrt(1 - w) + (w/2) int_0^1 mu' H(mu') / (mu + mu') dmu'), solved by Nystrom
iteration on 160 Gauss-Legendre nodes in t with mu' = t^2 (nodes crowd at mu' = 0, where H
varies fastest), iterated, then polished by Newton's method (the plain iteration converges slowly as
w -> 1); 200 nodes change no value by more than 1e-14 for w < 1. Check: H(1) = 2.90781 for w = 1 (Chandrasekhar's table), and
H(0.5), H(1) = 1.55603, 1.85010 for w = 0.9 (the values quoted in the team's notes).

Directions are rounded to float32 (what prism evaluates) and written as those values; the
oracle evaluates the formula at them in f64. Spectra are piecewise linear, held constant
outside their knots.

Output: tests/fixtures/brdf/oracle_lommel-seeliger.json, oracle_hapke.json, hapke_h_exact.json.
Run: python3 tools/oracles/planetary_oracle.py
"""
import json
import math
import os
import struct

OUT = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures", "brdf")
SPEC_A = {"lambda": [400.0, 550.0, 700.0], "values": [0.1, 0.6, 0.3]}
SPEC_B = {"lambda": [380.0, 500.0, 620.0, 780.0], "values": [0.9, 0.2, 0.05, 0.97]}
LAMBDAS = [300.0, 380.0, 450.0, 550.0, 633.0, 700.0, 830.0]


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def spec(value, lam):
    if not isinstance(value, dict):
        return float(value)
    xs, ys = value["lambda"], value["values"]
    if lam <= xs[0]:
        return ys[0]
    if lam >= xs[-1]:
        return ys[-1]
    for i in range(len(xs) - 1):
        if xs[i] <= lam <= xs[i + 1]:
            t = (lam - xs[i]) / (xs[i + 1] - xs[i])
            return ys[i] + t * (ys[i + 1] - ys[i])
    raise ValueError


def f32dir(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return [f32(math.sin(t) * math.cos(p)), f32(math.sin(t) * math.sin(p)), f32(math.cos(t))]


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


# ---------- exact H ----------

def gauss_legendre(n):
    xs, ws = [], []
    for i in range(1, n + 1):
        x = math.cos(math.pi * (i - 0.25) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, x
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
            dp = n * (x * p1 - p0) / (x * x - 1)
            dx = p1 / dp
            x -= dx
            if abs(dx) < 1e-16:
                break
        xs.append(x)
        ws.append(2 / ((1 - x * x) * dp * dp))
    return xs, ws


_GL = gauss_legendre(160)
# mu' = t^2, t in [0, 1]: dmu' = 2 t dt
NODES = [(((x + 1) / 2) ** 2, w * 0.5 * 2 * ((x + 1) / 2)) for x, w in zip(*_GL)]


def h_exact_solver(w):
    gamma = math.sqrt(max(1.0 - w, 0.0))
    mus = [m for m, _ in NODES]
    H = [1.0 + 2 * m for m in mus]

    def apply(H):
        return [
            1.0 / (gamma + 0.5 * w * sum(q * m2 * h2 / (m + m2) for (m2, q), h2 in zip(NODES, H)))
            for m in mus
        ]

    for _ in range(200):
        new = apply(H)
        delta = max(abs(a - b) for a, b in zip(new, H))
        H = new
        if delta < 1e-13:
            break
    # Newton on F_i = H_i (gamma + (w/2) sum_j q_j mu_j H_j/(mu_i + mu_j)) - 1 (the plain
    # iteration converges slowly as w -> 1)
    n = len(mus)
    for _ in range(30):
        K = [[0.5 * w * q * m2 / (m + m2) for (m2, q) in NODES] for m in mus]
        S = [gamma + sum(K[i][j] * H[j] for j in range(n)) for i in range(n)]
        F = [H[i] * S[i] - 1.0 for i in range(n)]
        J = [[H[i] * K[i][k] + (S[i] if i == k else 0.0) for k in range(n)] for i in range(n)]
        dx = solve(J, [-v for v in F])
        H = [h + d for h, d in zip(H, dx)]
        if max(abs(d) for d in dx) < 1e-15:
            break

    def h_at(x):
        return 1.0 / (gamma + 0.5 * w * sum(q * m2 * h2 / (x + m2) for (m2, q), h2 in zip(NODES, H)))

    return h_at


def solve(a, b):
    """Gaussian elimination with partial pivoting (a is overwritten)."""
    n = len(b)
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p], b[c], b[p] = a[p], a[c], b[p], b[c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            if f != 0.0:
                row, piv = a[r], a[c]
                for k in range(c, n):
                    row[k] -= f * piv[k]
                b[r] -= f * b[c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (b[r] - sum(a[r][k] * x[k] for k in range(r + 1, n))) / a[r][r]
    return x


# ---------- models ----------

def h_1981(x, w):
    g = math.sqrt(1 - w)
    return (1 + 2 * x) / (1 + 2 * g * x)


def h_2002(x, w):
    if x == 0:
        return 1.0
    g = math.sqrt(1 - w)
    r0 = (1 - g) / (1 + g)
    return 1.0 / (1 - w * x * (r0 + (1 - 2 * r0 * x) / 2 * math.log((1 + x) / x)))


def phase(params, cos_g):
    if params.get("phase", "hg1") == "hg2":
        b, c = params.get("b", 0.3), params.get("c", 0.5)
        back = (1 - b * b) / (1 - 2 * b * cos_g + b * b) ** 1.5
        fwd = (1 - b * b) / (1 + 2 * b * cos_g + b * b) ** 1.5
        return (1 + c) / 2 * back + (1 - c) / 2 * fwd
    xi = params.get("xi", -0.3)
    return (1 - xi * xi) / (1 + 2 * xi * cos_g + xi * xi) ** 1.5


def hapke(params, wi, wo, lam):
    l, v = unit(wi), unit(wo)
    mu0, mu = l[2], v[2]
    if mu0 <= 0 or mu <= 0:
        return 0.0
    w = spec(params.get("albedo", 0.5), lam)
    cos_g = max(-1.0, min(1.0, sum(a * b for a, b in zip(l, v))))
    g = math.acos(cos_g)
    b0, h = params.get("b0", 1.0), params.get("h", 0.06)
    B = b0 / (1 + math.tan(g / 2) / h) if g < math.pi else 0.0
    H = h_1981 if params.get("h_function", "hapke2002") == "hapke1981" else h_2002
    return w / (4 * math.pi) * (phase(params, cos_g) * (1 + B) + H(mu0, w) * H(mu, w) - 1) / (mu0 + mu)


def lommel_seeliger(params, wi, wo, lam):
    l, v = unit(wi), unit(wo)
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    return spec(params.get("albedo", 0.5), lam) / (4 * math.pi * (l[2] + v[2]))


# ---------- cases ----------

GEOMETRIES = [
    ((0.0, 0.0), (0.0, 0.0)),  # normal, retro
    ((30.0, 0.0), (30.0, 0.0)),  # retro
    ((30.0, 0.0), (30.5, 0.0)),  # near retro (inside the surge)
    ((30.0, 0.0), (32.0, 3.0)),
    ((45.0, 20.0), (45.0, 200.0)),  # mirror
    ((60.0, 0.0), (10.0, 90.0)),
    ((75.0, 10.0), (80.0, 190.0)),  # grazing forward
    ((85.0, 0.0), (85.0, 0.0)),  # grazing retro
    ((89.0, 45.0), (20.0, 300.0)),
    ((10.0, 0.0), (70.0, 180.0)),
    ((0.0, 0.0), (60.0, 33.0)),
    ((50.0, 120.0), (100.0, 0.0)),  # view below the horizon
]


def cases(model, fn, param_sets):
    out = []
    k = 0
    for params in param_sets:
        for (ti, pi), (to, po) in GEOMETRIES:
            wi, wo = f32dir(ti, pi), f32dir(to, po)
            lam = LAMBDAS[k % len(LAMBDAS)]
            k += 1
            out.append({"model": model, "params": params, "wi": wi, "wo": wo, "lambda_nm": lam,
                        "f": fn(params, wi, wo, lam)})
    return out


def write(name, obj):
    path = os.path.join(OUT, name)
    with open(path, "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")
    print("wrote", path)


def main():
    ls = cases("lommel-seeliger", lommel_seeliger, [{"albedo": 0.5}, {"albedo": 1.0}, {"albedo": SPEC_A}])
    write("oracle_lommel-seeliger.json", {"generator": "tools/oracles/planetary_oracle.py",
                                          "model": "lommel-seeliger", "cases": ls})
    hp = cases("hapke", hapke, [
        {},
        {"albedo": 0.9, "h_function": "hapke1981", "b0": 0.0, "xi": 0.0},
        {"albedo": SPEC_B, "b0": 2.0, "h": 0.02, "xi": 0.4},
        {"albedo": 1.0, "h_function": "hapke2002", "b0": 0.8, "h": 0.1, "phase": "hg2", "b": 0.4, "c": 0.6},
        {"albedo": SPEC_A, "h_function": "hapke1981", "b0": 1.0, "h": 0.5, "phase": "hg2", "b": 0.2, "c": -0.5},
    ])
    write("oracle_hapke.json", {"generator": "tools/oracles/planetary_oracle.py", "model": "hapke", "cases": hp})

    xs = [0.0, 1e-3, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    table = []
    for w in [0.1, 0.3, 0.5, 0.7, 0.9, 0.95, 0.99, 1.0]:
        h = h_exact_solver(w)
        table.append({"w": w, "x": xs, "h": [h(x) for x in xs]})
        print("w", w, "H(0.5)", round(h(0.5), 5), "H(1)", round(h(1.0), 5))
    write("hapke_h_exact.json", {
        "generator": "tools/oracles/planetary_oracle.py",
        "what": "exact isotropic H-function (Chandrasekhar 1950), Nystrom solution of "
                "1/H(mu) = sqrt(1-w) + (w/2) int_0^1 mu' H(mu')/(mu+mu') dmu' on 160 nodes",
        "table": table,
    })


if __name__ == "__main__":
    main()
