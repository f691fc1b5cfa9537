#!/usr/bin/env python3
"""Independent oracle for prism's `lafortune`, in mpmath (30 digits), written from Lafortune,
Foo, Torrance & Greenberg 1997 (SIGGRAPH), eq. 4 with a separate lobe albedo rho_j:

  f = rho_d/pi + sum_j rho_j max(0, Cx_j ux vx + Cy_j uy vy + Cz_j uz vz)^n_j

u = w_i, v = w_o normalised; a lobe exponent may be a spectrum (n_j(lambda)). Parameters as
prism names them: rho_d, lobe{1,2,3}_{cx,cy,cz,n,rho}; a lobe absent from `params` takes
prism's registry defaults (lobe 1: C = (-1,-1,1), n = 20, rho = 1; lobes 2, 3: rho = 0).
Run: python3 tools/oracles/lafortune_oracle.py
"""
import mpmath as mp

from _fixture import cases_for, pairs_generic, pairs_peaky, spec, write

mp.mp.dps = 30
SPEC_A = {"lambda": [400.0, 550.0, 700.0], "values": [0.1, 0.6, 0.3]}
SPEC_B = {"lambda": [380.0, 500.0, 620.0, 780.0], "values": [0.9, 0.2, 0.05, 0.7]}
SPEC_N = {"lambda": [400.0, 550.0, 700.0], "values": [5.0, 40.0, 300.0]}
DEFAULT = {"cx": -1.0, "cy": -1.0, "cz": 1.0, "n": 20.0}


def unit(v):
    v = [mp.mpf(c) for c in v]
    n = mp.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def lafortune(p, wi, wo, lam):
    u, v = unit(wi), unit(wo)
    if u[2] <= 0 or v[2] <= 0:
        return 0.0
    f = mp.mpf(spec(p.get("rho_d", 0.5), lam)) / mp.pi
    for j in (1, 2, 3):
        get = lambda key: p.get(f"lobe{j}_{key}", DEFAULT.get(key, 1.0 if j == 1 else 0.0))
        rho = mp.mpf(spec(get("rho"), lam))
        n = mp.mpf(spec(get("n"), lam))
        b = get("cx") * u[0] * v[0] + get("cy") * u[1] * v[1] + get("cz") * u[2] * v[2]
        if b > 0:
            f += rho * b ** n
    return f


def main():
    g = pairs_generic()
    sets = [
        ({"rho_d": 0.5, "lobe1_n": 20.0, "lobe1_rho": 1.0}, g),
        ({"rho_d": SPEC_A, "lobe1_n": 8.0, "lobe1_rho": SPEC_B,
          "lobe2_cx": 0.9, "lobe2_cy": 0.9, "lobe2_cz": 0.9, "lobe2_n": 5.0, "lobe2_rho": 0.8,
          "lobe3_cx": 0.0, "lobe3_cy": 0.0, "lobe3_cz": 1.0, "lobe3_n": 2.0, "lobe3_rho": 0.3}, g),
        ({"rho_d": 0.0, "lobe1_cx": -1.0, "lobe1_cy": -0.3, "lobe1_cz": 0.8, "lobe1_n": 50.0,
          "lobe1_rho": 3.0}, g),
        ({"rho_d": 0.2, "lobe1_n": SPEC_N, "lobe1_rho": SPEC_A,
          "lobe2_cx": 0.7, "lobe2_cy": 0.7, "lobe2_cz": 1.0, "lobe2_n": 3.0, "lobe2_rho": 0.5}, g),
        ({"rho_d": 0.0, "lobe1_n": 1e5, "lobe1_rho": 1e4}, pairs_peaky([0.0, 1e-3, 3e-3, 6e-3])),
        ({"rho_d": 0.1, "lobe1_cx": 0.5, "lobe1_cy": -0.5, "lobe1_cz": 0.2, "lobe1_n": 0.0,
          "lobe1_rho": 0.25}, g),
    ]
    write("lafortune", cases_for("lafortune", sets, lafortune), "tools/oracles/lafortune_oracle.py")


if __name__ == "__main__":
    main()
