#!/usr/bin/env python3
"""Independent oracle for prism's `strauss`, in mpmath (30 digits), written from Strauss 1990
(IEEE CG&A 10(6)) as summarised in /work/shared/notes/references-wave2.md, section 3:

  Q_d = (n.l) d r_d C,  d = 1 - m s,  r_d = (1 - s^3)(1 - t)
  Q_s = max(0, r.v)^h r_j C_s,  h = 3/(1 - s),  r = 2(n.l)n - l   (mirror of the light)
  r_n = (1 - t) - r_d,  j = F(x_i) G(x_i) G(x_o),  r_j = min(1, r_n + (r_n + k_j) j)
  C_s = 1 + m (1 - F(x_i))(C - 1)
  F(x) = (1/(x-kf)^2 - 1/kf^2)/(1/(1-kf)^2 - 1/kf^2),  G(x) = (1/(1-kg)^2 - 1/(x-kg)^2)/(1/(1-kg)^2 - 1/kg^2)
  x = theta/(pi/2) (theta from atan2(|xy|, z)),  kf = 1.12, kg = 1.01, kj = 0.1
  prism's BRDF: f = (Q_d + Q_s)/(pi n.l)

Run: python3 tools/oracles/strauss_oracle.py
"""
import mpmath as mp

from _fixture import cases_for, pairs_generic, pairs_peaky, spec, write

mp.mp.dps = 30
SPEC_A = {"lambda": [400.0, 550.0, 700.0], "values": [0.1, 0.6, 0.3]}
SPEC_B = {"lambda": [380.0, 500.0, 620.0, 780.0], "values": [0.9, 0.2, 0.05, 0.7]}
KF, KG, KJ = mp.mpf("1.12"), mp.mpf("1.01"), mp.mpf("0.1")


def unit(v):
    v = [mp.mpf(c) for c in v]
    n = mp.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def F(x):
    return (1 / (x - KF) ** 2 - 1 / KF ** 2) / (1 / (1 - KF) ** 2 - 1 / KF ** 2)


def G(x):
    return (1 / (1 - KG) ** 2 - 1 / (x - KG) ** 2) / (1 / (1 - KG) ** 2 - 1 / KG ** 2)


def angle_x(w):
    return mp.atan2(mp.sqrt(w[0] ** 2 + w[1] ** 2), w[2]) / (mp.pi / 2)


def strauss(p, wi, wo, lam):
    l, v = unit(wi), unit(wo)
    if l[2] <= 0 or v[2] <= 0:
        return 0.0
    C = mp.mpf(spec(p["color"], lam))
    s, m, t = mp.mpf(p["smoothness"]), mp.mpf(p["metalness"]), mp.mpf(p["transparency"])
    rd = (1 - s ** 3) * (1 - t)
    d = 1 - m * s
    rn = (1 - t) - rd
    h = 3 / (1 - s)
    xi, xo = angle_x(l), angle_x(v)
    j = F(xi) * G(xi) * G(xo)
    rj = min(mp.mpf(1), rn + (rn + KJ) * j)
    cs = 1 + m * (1 - F(xi)) * (C - 1)
    r = [2 * l[2] * (1 if i == 2 else 0) - l[i] for i in range(3)]
    rv = sum(r[i] * v[i] for i in range(3))
    qs = rv ** h * rj * cs if rv > 0 else 0
    qd = l[2] * d * rd * C
    return (qd + qs) / (mp.pi * l[2])


def main():
    g = pairs_generic()
    sets = [
        ({"color": 0.7, "smoothness": 0.5, "metalness": 0.0, "transparency": 0.0}, g),
        ({"color": SPEC_A, "smoothness": 0.8, "metalness": 1.0, "transparency": 0.0}, g),
        ({"color": SPEC_B, "smoothness": 0.3, "metalness": 0.5, "transparency": 0.4}, g),
        ({"color": 1.0, "smoothness": 0.99, "metalness": 0.2, "transparency": 0.0},
         pairs_peaky([0.0, 0.02, 0.05, 0.1])),
        ({"color": 0.5, "smoothness": 0.0, "metalness": 0.0, "transparency": 0.0}, g),
        ({"color": 0.8, "smoothness": 0.5, "metalness": 0.5, "transparency": 0.0}, g),
    ]
    write("strauss", cases_for("strauss", sets, strauss), "tools/oracles/strauss_oracle.py")


if __name__ == "__main__":
    main()
