#!/usr/bin/env python3
"""Mitsuba 3 oracle values for prism's microfacet models.

Writes tests/fixtures/brdf/mitsuba_microfacet.json: f_r = mi.BSDF.eval(ctx, si, wo) / cos(theta_light)
for `roughconductor`, `roughplastic` and `plastic` (its non-delta part) at fixed direction pairs.

Run from the repository root:  python3 tools/mitsuba/brdf_values.py
Needs `pip install mitsuba` (tested with 3.9.1). Variant `scalar_rgb` with grey (constant)
reflectances and real constant eta/k, so the spectral dimension is trivial: every channel is equal
and the values hold at any wavelength.

Conventions: prism's w_i points to the light, w_o to the viewer. Mitsuba's si.wi is the direction
the radiance leaves toward (the viewer) and `wo` the light side, and eval() includes |cos| of the
light direction, which is divided out here. Directions are stored as the float32 vectors Mitsuba
saw, so the Rust side evaluates at identical inputs.
"""
import json
import math
import os
import sys

import mitsuba as mi

mi.set_variant("scalar_rgb")

OUT = os.path.join("tests", "fixtures", "brdf", "mitsuba_microfacet.json")


def direction(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    v = mi.Vector3f(math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t))
    return [float(v.x), float(v.y), float(v.z)]


# (theta_i, phi_i, theta_o, phi_o) in degrees: light, viewer
PAIRS = [
    (0, 0, 0, 0),
    (30, 0, 30, 180),  # mirror configuration
    (30, 0, 35, 180),  # just off the mirror
    (30, 0, 45, 180),
    (45, 20, 50, 200),
    (60, 0, 60, 180),
    (60, 0, 20, 180),
    (20, 0, 70, 90),  # out of plane
    (75, 10, 75, 190),
    (85, 0, 85, 180),  # grazing mirror
    (85, 0, 40, 0),  # grazing, backward
    (10, 45, 80, 250),
    (50, 300, 15, 60),
    (70, 135, 30, 315),
]


def eval_bsdf(bsdf, wi_light, wo_view):
    si = mi.SurfaceInteraction3f()
    si.p = mi.Point3f(0, 0, 0)
    si.n = mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(si.n)
    si.uv = mi.Point2f(0.5, 0.5)
    si.wi = mi.Vector3f(*wo_view)
    ctx = mi.BSDFContext()
    v = bsdf.eval(ctx, si, mi.Vector3f(*wi_light))
    chans = [float(v[0]), float(v[1]), float(v[2])]
    assert max(chans) - min(chans) <= 1e-6 * max(1e-30, max(chans)), chans
    cos_l = float(mi.Vector3f(*wi_light).z)
    return chans[0] / cos_l


def case(name, mitsuba_dict, prism_model, prism_params):
    bsdf = mi.load_dict(mitsuba_dict)
    rows = []
    for ti, pi, to, po in PAIRS:
        wi, wo = direction(ti, pi), direction(to, po)
        rows.append({"angles_deg": [ti, pi, to, po], "wi": wi, "wo": wo, "f": eval_bsdf(bsdf, wi, wo)})
    return {"name": name, "mitsuba": mitsuba_dict, "model": prism_model, "params": prism_params, "pairs": rows}


def main():
    cases = []
    for dist in ["beckmann", "ggx"]:
        for alpha in [0.05, 0.1, 0.3, 0.7]:
            cases.append(case(
                f"roughconductor-{dist}-a{alpha}-eta1.5-k0",
                {"type": "roughconductor", "distribution": dist, "alpha": alpha, "eta": 1.5, "k": 0.0},
                "cook-torrance",
                {"preset": "mitsuba", "distribution": dist, "alpha": alpha, "fresnel": "dielectric", "eta": 1.5},
            ))
        cases.append(case(
            f"roughconductor-{dist}-aniso-0.1-0.4",
            {"type": "roughconductor", "distribution": dist, "alpha_u": 0.1, "alpha_v": 0.4, "eta": 1.5, "k": 0.0},
            "cook-torrance",
            {"preset": "mitsuba", "distribution": dist, "alpha_u": 0.1, "alpha_v": 0.4, "fresnel": "dielectric",
             "eta": 1.5},
        ))
        # a conductor with constant n, k: prism side plugs a test-local ScalarSpectral in
        cases.append(case(
            f"roughconductor-{dist}-a0.2-eta0.2-k3",
            {"type": "roughconductor", "distribution": dist, "alpha": 0.2, "eta": 0.2, "k": 3.0},
            "cook-torrance",
            {"preset": "mitsuba", "distribution": dist, "alpha": 0.2, "conductor_eta": 0.2, "conductor_k": 3.0},
        ))
    # rough plastic: diffuse base under a rough dielectric coating. The specular (coating) part and
    # the diffuse part are separate cases: zero diffuse_reflectance leaves the coating alone, zero
    # specular_reflectance the diffuse base (whose table Mitsuba integrates with its own quadrature).
    for dist in ["beckmann", "ggx"]:
        for alpha in [0.05, 0.1, 0.3, 0.6]:
            cases.append(case(
                f"roughplastic-specular-{dist}-a{alpha}",
                {"type": "roughplastic", "distribution": dist, "alpha": alpha,
                 "diffuse_reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}},
                "roughplastic",
                {"distribution": dist, "alpha": alpha, "diffuse_reflectance": 0.0, "part": "specular"},
            ))
            for nonlinear in [False, True]:
                cases.append(case(
                    f"roughplastic-diffuse-{dist}-a{alpha}-nl{int(nonlinear)}",
                    {"type": "roughplastic", "distribution": dist, "alpha": alpha,
                     "diffuse_reflectance": {"type": "rgb", "value": [0.6, 0.6, 0.6]},
                     "specular_reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}, "nonlinear": nonlinear},
                    "roughplastic",
                    {"distribution": dist, "alpha": alpha, "diffuse_reflectance": 0.6, "specular_reflectance": 0.0,
                     "nonlinear": nonlinear, "part": "diffuse"},
                ))
    cases.append(case(
        "roughplastic-ggx-a0.2-ior1.9-spec0.7",
        {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2, "int_ior": 1.9, "ext_ior": 1.0,
         "diffuse_reflectance": {"type": "rgb", "value": [0.3, 0.3, 0.3]},
         "specular_reflectance": {"type": "rgb", "value": [0.7, 0.7, 0.7]}},
        "roughplastic",
        {"distribution": "ggx", "alpha": 0.2, "int_ior": 1.9, "ext_ior": 1.0, "diffuse_reflectance": 0.3,
         "specular_reflectance": 0.7, "part": "both"},
    ))
    # smooth plastic: only the diffuse part is visible to eval (the coating's specular is a delta)
    for rho, nonlinear, ior in [(0.5, False, 1.49), (0.8, True, 1.49), (0.2, False, 1.7)]:
        cases.append(case(
            f"plastic-rho{rho}-nl{int(nonlinear)}-ior{ior}",
            {"type": "plastic", "int_ior": ior, "diffuse_reflectance": {"type": "rgb", "value": [rho] * 3},
             "nonlinear": nonlinear},
            "plastic",
            {"int_ior": ior, "diffuse_reflectance": rho, "nonlinear": nonlinear},
        ))
    doc = {
        "generator": "tools/mitsuba/brdf_values.py",
        "mitsuba_version": mi.__version__,
        "variant": mi.variant(),
        "note": "f = eval(ctx, si, wo)/cos(theta_light); wi = light, wo = viewer (prism convention)",
        "cases": cases,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
    print(f"wrote {OUT}: {len(cases)} cases x {len(PAIRS)} pairs", file=sys.stderr)


if __name__ == "__main__":
    main()
