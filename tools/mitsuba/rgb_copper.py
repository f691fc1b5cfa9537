#!/usr/bin/env python3
"""Mitsuba 3 `scalar_rgb` reference for prism's `rgb` spectral mode.

Writes, under tests/fixtures/mitsuba/:

* `rgb_copper.exr`: `rgb_copper.xml` rendered by Mitsuba 3.9.1 `scalar_rgb` (linear sRGB,
  float32, 128 x 128, box filter, `direct` with emitter_samples=1 and bsdf_samples=0, the
  `multijitter` sampler, --spp samples per pixel, seed 0);
* `rgb_copper.json`: what was run, and the reference's own noise: the same scene rendered with
  seed 1 and compared with seed 0 by the project's metric (conventions §5: linear sRGB -> XYZ with
  the IEC 4-digit matrix -> CIELAB, white D65 xy (0.3127, 0.3290), Y_w = 1 -> CIEDE2000; "lit"
  pixels have reference Y > 1e-3). Each image's own error is about 1/sqrt(2) of that difference;
* `rgb_reductions.json`: the linear sRGB Mitsuba makes of spectral inputs when it loads them in
  `scalar_rgb` (read back with `mi.traverse`), for tests/rgb_mode.rs to hold prism's reductions
  (src/render/rgb.rs) to.

Run from the repository root:  python3 tools/mitsuba/rgb_copper.py [--spp 4096]
Needs `pip install mitsuba==3.9.1 colour-science numpy`.

`timing_setup(...)` is what tools/bench/plan_vs_rgb.py imports to time Mitsuba on the same scene.
"""
import argparse
import json
import os
import time

import numpy as np

HERE = os.path.join("tests", "fixtures", "mitsuba")
XML = os.path.join(HERE, "rgb_copper.xml")

SRGB_TO_XYZ = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
D65_XY = np.array([0.3127, 0.3290])


def delta_e_stats(test_rgb, ref_rgb):
    """Conventions §5: mean and nearest-rank p99 of lit ΔE00, and the lit count."""
    import colour

    xyz_t = test_rgb.reshape(-1, 3) @ SRGB_TO_XYZ.T
    xyz_r = ref_rgb.reshape(-1, 3) @ SRGB_TO_XYZ.T
    lit = xyz_r[:, 1] > 1e-3
    de = colour.delta_E(
        colour.XYZ_to_Lab(xyz_r[lit], D65_XY), colour.XYZ_to_Lab(xyz_t[lit], D65_XY), method="CIE 2000"
    )
    de = np.sort(de)
    p99 = float(de[int(np.ceil(0.99 * len(de))) - 1]) if len(de) else 0.0
    return {"mean": float(de.mean()) if len(de) else 0.0, "p99": p99, "max": float(de.max()), "lit": int(lit.sum())}


def load(mi, res=128, spp=4096, seed=0, sampler="multijitter"):
    return mi.load_file(XML, res=str(res), spp=str(spp), seed=str(seed), sampler=sampler)


def render(mi, scene, seed=0):
    return np.array(mi.render(scene, seed=seed), dtype=np.float32)


def timing_setup(variant, res, spp, samplers=("independent", "multijitter", "ldsampler")):
    """Mitsuba scenes of the copper scene at `res` x `res`, `spp`, one per sampler, loaded and
    rendered once (the warm-up; for LLVM variants it also compiles the kernels). Returns a
    function `run(sampler, seed) -> seconds` that times `mi.render` alone."""
    import mitsuba as mi

    mi.set_variant(variant)
    scenes = {s: load(mi, res=res, spp=spp, sampler=s) for s in samplers}

    def render_once(scene, seed):
        img = mi.render(scene, seed=seed)
        if "llvm" in variant:
            import drjit as dr

            dr.eval(img)
            dr.sync_thread()
        return img

    for sc in scenes.values():
        render_once(sc, 0)

    def run(sampler, seed):
        mi.set_variant(variant)
        t = time.perf_counter()
        render_once(scenes[sampler], seed)
        return time.perf_counter() - t

    return run


def reductions(mi):
    """Mitsuba's own linear sRGB for the spectral inputs prism reduces."""
    data = os.path.join(os.path.dirname(mi.__file__), "data", "ior")

    def values(d):
        p = mi.traverse(mi.load_dict(d))
        return {k: [float(x) for x in np.atleast_1d(np.array(p[k]))] for k in p.keys()}

    out = {}
    for name in ("Cu", "Cu_palik", "Ni_palik"):
        v = values({"type": "roughconductor", "material": name})
        out[f"material:{name}"] = {"eta": v["eta.value"], "k": v["k.value"]}
    floor = [(360, 0.35), (400, 0.35), (500, 0.42), (600, 0.45), (700, 0.47), (830, 0.47)]
    out["reflectance:floor"] = values({"type": "diffuse", "reflectance": {"type": "spectrum", "value": floor}})[
        "reflectance.value"
    ]
    over = [(360, 0.0), (500, 0.0), (600, 1.5), (830, 1.5)]
    out["reflectance:clamped"] = values({"type": "diffuse", "reflectance": {"type": "spectrum", "value": over}})[
        "reflectance.value"
    ]
    light = [(360, 30), (450, 34), (550, 40), (650, 46), (750, 50), (830, 52)]
    out["emitter:light"] = values({"type": "point", "intensity": {"type": "spectrum", "value": light}})[
        "intensity.value"
    ]
    out["emitter:constant3"] = values({"type": "point", "intensity": {"type": "spectrum", "value": 3.0}})[
        "intensity.value"
    ]
    # explicit eta/k spectra of a conductor: the <spectrum> rule (D65-weighted), not material=
    v = values(
        {
            "type": "roughconductor",
            "eta": {"type": "spectrum", "filename": os.path.join(data, "Cu.eta.spd")},
            "k": {"type": "spectrum", "filename": os.path.join(data, "Cu.k.spd")},
        }
    )
    out["spectrum-file:Cu"] = {"eta": v["eta.value"], "k": v["k.value"]}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spp", type=int, default=4096)
    args = ap.parse_args()
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    scene = load(mi, spp=args.spp)
    t = time.perf_counter()
    a = render(mi, scene, seed=0)
    seconds = time.perf_counter() - t
    b = render(mi, scene, seed=1)
    noise = delta_e_stats(b, a)
    mi.Bitmap(a).write(os.path.join(HERE, "rgb_copper.exr"))
    meta = {
        "mitsuba": mi.__version__,
        "variant": mi.variant(),
        "scene": XML,
        "spp": args.spp,
        "sampler": "multijitter",
        "seed": 0,
        "seconds_seed0": seconds,
        "seed0_vs_seed1_delta_e00": noise,
        "command": f"python3 tools/mitsuba/rgb_copper.py --spp {args.spp}",
    }
    with open(os.path.join(HERE, "rgb_copper.json"), "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    red = {"mitsuba": mi.__version__, "variant": mi.variant(), "values": reductions(mi)}
    with open(os.path.join(HERE, "rgb_reductions.json"), "w") as f:
        json.dump(red, f, indent=2)
        f.write("\n")
    print(json.dumps(meta, indent=2))


if __name__ == "__main__":
    main()
