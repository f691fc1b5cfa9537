#!/usr/bin/env python3
"""Independent oracle for prism's `ashikhmin-shirley`, in mpmath (30 digits), written from
Ashikhmin & Shirley 2000 (JGT 5(2)), eqs. 4 and 5, not from prism's code:

  h    = (k1 + k2)/|k1 + k2|
  rho_s = sqrt((nu+1)(nv+1))/(8 pi) * (n.h)^((nu (h.u)^2 + nv (h.v)^2)/(1 - (n.h)^2))
          / ((k.h) max(n.k1, n.k2)) * F(k.h)
  F    = Rs + (1 - Rs)(1 - k.h)^5                      (fresnel = schlick)
       = exact conductor Fresnel, complex Snell's law   (fresnel = conductor, eta + i k)
  rho_d = 28/(23 pi) Rd (1 - Rs) (1 - (1 - n.k1/2)^5)(1 - (1 - n.k2/2)^5)
          (conductor: Rs = |(eta - 1)/(eta + 1)|^2 at normal incidence)

The exponent is evaluated as printed (with the 1 - (n.h)^2 division, at 30 digits); at h = n
the power is 1. Run: python3 tools/oracles/ashikhmin_shirley_oracle.py
"""
import mpmath as mp

from _fixture import cases_for, pairs_generic, pairs_peaky, spec, write

mp.mp.dps = 30
SPEC_A = {"lambda": [400.0, 550.0, 700.0], "values": [0.1, 0.6, 0.3]}
SPEC_B = {"lambda": [380.0, 500.0, 620.0, 780.0], "values": [0.9, 0.2, 0.05, 0.7]}
ETA = {"lambda": [400.0, 600.0, 800.0], "values": [1.2, 0.3, 0.15]}
KAPPA = {"lambda": [400.0, 600.0, 800.0], "values": [2.2, 3.0, 5.0]}


def unit(v):
    v = [mp.mpf(c) for c in v]
    n = mp.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def fresnel_conductor(c, eta):
    """Unpolarised reflectance from vacuum onto eta = n + ik at cos(theta) = c (complex Snell)."""
    s2 = 1 - c * c
    ct = mp.sqrt(1 - s2 / (eta * eta))
    rs = (c - eta * ct) / (c + eta * ct)
    rp = (eta * c - ct) / (eta * c + ct)
    return (abs(rs) ** 2 + abs(rp) ** 2) / 2


def ashikhmin_shirley(p, wi, wo, lam):
    k1, k2 = unit(wi), unit(wo)
    if k1[2] <= 0 or k2[2] <= 0:
        return 0.0
    nu, nv, rd = mp.mpf(p["nu"]), mp.mpf(p["nv"]), mp.mpf(spec(p["rd"], lam))
    s = [k1[i] + k2[i] for i in range(3)]
    h = unit(s)
    kh = sum(k1[i] * h[i] for i in range(3))
    one_minus = 1 - h[2] * h[2]
    expo = (nu * h[0] ** 2 + nv * h[1] ** 2) / one_minus if one_minus > 0 else mp.mpf(0)
    if p.get("fresnel") == "conductor":
        eta = mp.mpc(spec(p["eta"], lam), spec(p["k"], lam))
        F = fresnel_conductor(kh, eta)
        rs = abs((eta - 1) / (eta + 1)) ** 2
    else:
        rs = mp.mpf(spec(p["rs"], lam))
        F = rs + (1 - rs) * (1 - kh) ** 5
    spec_part = mp.sqrt((nu + 1) * (nv + 1)) / (8 * mp.pi) * h[2] ** expo / (kh * max(k1[2], k2[2])) * F
    diff = 28 / (23 * mp.pi) * rd * (1 - rs) * (1 - (1 - k1[2] / 2) ** 5) * (1 - (1 - k2[2] / 2) ** 5)
    return spec_part + diff


def main():
    g = pairs_generic()
    sets = [
        ({"rs": 0.05, "rd": 0.5, "nu": 100.0, "nv": 100.0}, g),
        ({"rs": SPEC_A, "rd": SPEC_B, "nu": 10.0, "nv": 1000.0}, g),
        ({"rs": 0.0, "rd": 1.0, "nu": 0.0, "nv": 0.0}, g),
        ({"rs": 1.0, "rd": 0.0, "nu": 1e4, "nv": 10.0}, pairs_peaky([0.0, 0.003, 0.01, 0.03])),
        ({"rs": 0.5, "rd": 0.5, "nu": 1e6, "nv": 1e6}, pairs_peaky([0.0, 3e-4, 1e-3, 2e-3])),
        ({"fresnel": "conductor", "eta": ETA, "k": KAPPA, "rd": 0.3, "nu": 300.0, "nv": 30.0}, g),
        ({"fresnel": "conductor", "eta": 0.2, "k": 3.5, "rd": 0.0, "nu": 50.0, "nv": 50.0}, g),
    ]
    write("ashikhmin-shirley", cases_for("ashikhmin-shirley", sets, ashikhmin_shirley),
          "tools/oracles/ashikhmin_shirley_oracle.py")


if __name__ == "__main__":
    main()
