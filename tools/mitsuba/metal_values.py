#!/usr/bin/env python3
"""Mitsuba 3 oracle values for prism's spectral conductor Cook-Torrance.

Writes tests/fixtures/metals/mitsuba_roughconductor.json: f_r = mi.BSDF.eval(ctx, si, wo) / cos(theta_light)
for `roughconductor` with Mitsuba's measured `material="Cu"` (= prism `Cu:mitsuba`) and
`material="Ni_palik"` (= prism `Ni:palik`), Beckmann and GGX, at fixed direction pairs and fixed
wavelengths (variant `scalar_spectral`: si.wavelengths is set to 4 wavelengths per call, so eta(lambda)
and k(lambda) come from Mitsuba's own .spd tables and its own fresnel_conductor).

Run from the repository root:  python3 tools/mitsuba/metal_values.py   (mitsuba 3.9.1)

Conventions: prism's w_i points to the light, w_o to the viewer. Mitsuba's si.wi is the viewer side,
eval()'s `wo` the light side, and eval() includes |cos| of the light direction, divided out here.
Directions are stored as the float32 vectors Mitsuba saw.
"""
import json
import math
import os

import mitsuba as mi

mi.set_variant("scalar_spectral")

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
OUT = os.path.join(ROOT, "tests", "fixtures", "metals", "mitsuba_roughconductor.json")

WAVELENGTHS = [[400.0, 450.0, 500.0, 550.0], [600.0, 650.0, 700.0, 800.0]]

# (theta_i, phi_i, theta_o, phi_o) in degrees: light, viewer
PAIRS = [
    (0, 0, 0, 0),
    (30, 0, 30, 180),
    (30, 0, 40, 180),
    (45, 20, 50, 200),
    (60, 0, 60, 180),
    (70, 0, 20, 180),
    (20, 0, 70, 90),
    (80, 10, 80, 190),
    (85, 0, 85, 180),
    (10, 45, 80, 250),
]

MATERIALS = [("Cu", "Cu:mitsuba"), ("Ni_palik", "Ni:palik")]


def direction(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    v = mi.Vector3f(math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t))
    return [float(v.x), float(v.y), float(v.z)]


def eval_bsdf(bsdf, wi_light, wo_view, lambdas):
    si = mi.SurfaceInteraction3f()
    si.p = mi.Point3f(0, 0, 0)
    si.n = mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(si.n)
    si.uv = mi.Point2f(0.5, 0.5)
    si.wi = mi.Vector3f(*wo_view)
    si.wavelengths = mi.Spectrum(lambdas)
    v = bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*wi_light))
    cos_l = float(mi.Vector3f(*wi_light).z)
    return [float(v[j]) / cos_l for j in range(4)]


def main():
    cases = []
    for material, prism_id in MATERIALS:
        for dist in ["beckmann", "ggx"]:
            for alpha in [0.1, 0.3]:
                d = {"type": "roughconductor", "material": material, "distribution": dist, "alpha": alpha}
                bsdf = mi.load_dict(d)
                rows = []
                for ti, pi, to, po in PAIRS:
                    wi, wo = direction(ti, pi), direction(to, po)
                    lam, f = [], []
                    for group in WAVELENGTHS:
                        lam += group
                        f += eval_bsdf(bsdf, wi, wo, group)
                    rows.append({"angles_deg": [ti, pi, to, po], "wi": wi, "wo": wo, "wavelength_nm": lam, "f": f})
                cases.append(
                    {
                        "name": f"roughconductor {material} {dist} alpha={alpha}",
                        "mitsuba": d,
                        "model": "cook-torrance",
                        "params": {"preset": "mitsuba", "fresnel": "conductor", "metal": prism_id,
                                   "distribution": dist, "alpha": alpha},
                        "pairs": rows,
                    }
                )
    doc = {"generator": "tools/mitsuba/metal_values.py", "mitsuba": mi.__version__, "variant": "scalar_spectral",
           "cases": cases}
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print("wrote", os.path.relpath(OUT, ROOT), len(cases), "cases")


if __name__ == "__main__":
    main()
