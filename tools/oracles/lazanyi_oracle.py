#!/usr/bin/env python3
"""Independent mpmath oracle of the Lazanyi & Szirmay-Kalos 2005 conductor Fresnel
approximation ("Fresnel term approximations for metals", WSCG 2005 short papers):

    F_LSK(c) = ((n-1)^2 + 4 n (1-c)^5 + k^2) / ((n+1)^2 + k^2)  -  a c (1-c)^alpha

with alpha = 6 and `a` chosen so that F_LSK is exact at c = 1/7, where c(1-c)^6 peaks
(N. Hoffman, "Fresnel equations considered harmful", EGSR 2019 / MAM workshop):

    a = (F_base(1/7) - F_exact(1/7)) / ((1/7)(6/7)^6).

F_exact is computed here with complex arithmetic (Born & Wolf section 14.2 / Fresnel with a
complex index): eta = n + ik, cos_t = sqrt(1 - (1 - c^2)/eta^2) (principal root),
r_s = (c - eta cos_t)/(c + eta cos_t), r_p = (eta c - cos_t)/(eta c + cos_t),
F = (|r_s|^2 + |r_p|^2)/2, at 50 significant digits. Nothing from prism's code is used.

Output: tests/fixtures/brdf/oracle_lazanyi.json: cases (n, k, c, exact, lsk, schlick).
Run: python3 tools/oracles/lazanyi_oracle.py
"""
import json
import os

import mpmath as mp

mp.mp.dps = 50
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fixtures", "brdf",
                   "oracle_lazanyi.json")

# (n, k) spanning the visible constants of Cu, Ni, Au, Ag, Al (Johnson & Christy, Rakic)
NK = [(0.27, 3.41), (1.1, 2.5), (0.05, 4.0), (1.5, 3.0), (1.97, 3.72), (0.13, 3.2), (0.96, 6.69), (0.47, 2.4)]
COS = [0.0, 0.01, 0.05, 0.1, mp.mpf(1) / 7, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 0.99, 1.0]


def exact(c, n, k):
    c = mp.mpf(c)
    eta = mp.mpc(n, k)
    cos_t = mp.sqrt(1 - (1 - c * c) / (eta * eta))
    rs = (c - eta * cos_t) / (c + eta * cos_t)
    rp = (eta * c - cos_t) / (eta * c + cos_t)
    return (abs(rs) ** 2 + abs(rp) ** 2) / 2


def base(c, n, k):
    c, n, k = mp.mpf(c), mp.mpf(n), mp.mpf(k)
    return ((n - 1) ** 2 + 4 * n * (1 - c) ** 5 + k * k) / ((n + 1) ** 2 + k * k)


def lsk(c, n, k):
    c7 = mp.mpf(1) / 7
    a = (base(c7, n, k) - exact(c7, n, k)) / (c7 * (1 - c7) ** 6)
    c = mp.mpf(c)
    return base(c, n, k) - a * c * (1 - c) ** 6


def schlick(c, n, k):
    f0 = exact(1, n, k)
    return f0 + (1 - f0) * (1 - mp.mpf(c)) ** 5


def main():
    cases = []
    for n, k in NK:
        for c in COS:
            cases.append({"n": n, "k": k, "cos": float(c), "exact": float(exact(c, n, k)),
                          "lsk": float(lsk(c, n, k)), "schlick": float(schlick(c, n, k))})
    with open(OUT, "w") as f:
        json.dump({"source": "tools/oracles/lazanyi_oracle.py (mpmath, 50 digits)", "cases": cases}, f, indent=1)
        f.write("\n")
    print(f"wrote {len(cases)} cases to {OUT}")


if __name__ == "__main__":
    main()
