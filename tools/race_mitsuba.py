#!/usr/bin/env python3
"""Equal-error race: render time prism `auto` and Mitsuba 3 need to reach a mean lit ΔE00
threshold against prism's pixel-integrated reference (docs/convergence.md, conventions §5).

The scene is the copper sphere (tests/fixtures/mitsuba/rgb_copper.xml for Mitsuba,
rgb_copper.toml, its twin, for prism). The reference is prism `grid:1` at --ref-spp stratified
box-filtered samples (seed 0x5eed0001). Every error is measured by `prism diff --json` (the
project's one implementation of conventions §5), on EXRs both renderers write.

For each renderer, spp doubles from 1 until every threshold is met, --max-spp is passed or a
render takes longer than --max-seconds. Timing (conventions §5): prism = `seconds` of its
`--stats` JSON without load and write (bvh + plan + precompute + render); Mitsuba = `mi.render`
alone after a warm-up render, `direct` with emitter_samples=1, bsdf_samples=0, the XML's
sampler (multijitter). Median of --runs runs for renders under 1 s, else one run.

Run from the repository root after `cargo build --release`:
    python3 tools/race_mitsuba.py [--variants scalar_spectral,llvm_ad_spectral] [--out DIR]
Needs `pip install mitsuba` (3.9.1 was used). A variant that fails to load or render (e.g.
llvm_ad_spectral where the system LLVM cannot compile its kernels) is reported and skipped.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

PRISM = os.path.join("target", "release", "prism")
TOML = os.path.join("tests", "fixtures", "mitsuba", "rgb_copper.toml")
XML = os.path.join("tests", "fixtures", "mitsuba", "rgb_copper.xml")
REF_SEED = 0x5EED0001


def prism_render(out, res, spp, mode, seed=0, stats=None):
    cmd = [PRISM, "render", TOML, "-o", out, "--width", str(res), "--height", str(res),
           "--spp", str(spp), "--spectral", mode, "--seed", str(seed), "--quiet"]
    if stats:
        cmd += ["--stats", stats]
    subprocess.run(cmd, check=True)


def diff(ref, test):
    o = subprocess.run([PRISM, "diff", ref, test, "--json"], check=True, capture_output=True, text=True)
    return json.loads(o.stdout)


def median_time(f, runs):
    t = [f()]
    if t[0] < 1.0:
        t += [f() for _ in range(runs - 1)]
    return statistics.median(t), len(t)


def prism_curve(tmp, ref, args, log):
    def one(spp):
        out, st = os.path.join(tmp, f"prism_{spp}.exr"), os.path.join(tmp, "s.json")

        def run():
            prism_render(out, args.res, spp, "auto", stats=st)
            s = json.load(open(st))["seconds"]
            return s["bvh"] + s["plan"] + s["precompute"] + s["render"]
        sec, n = median_time(run, args.runs)
        return sec, n, out
    return curve("prism auto", one, ref, args, log)


def mitsuba_curve(variant, tmp, ref, args, log):
    import mitsuba as mi
    import drjit as dr
    mi.set_variant(variant)
    scene = mi.load_file(XML, res=args.res, spp=1)

    def one(spp):
        out = os.path.join(tmp, f"{variant}_{spp}.exr")
        img = mi.render(scene, spp=spp)  # warm-up (and the llvm kernels' compilation)
        dr.eval(img)
        mi.Bitmap(img).write(out)  # deterministic: the timed renders make the same image

        def run():
            t = time.perf_counter()
            im = mi.render(scene, spp=spp)
            dr.eval(im)
            dr.sync_thread()
            return time.perf_counter() - t
        sec, n = median_time(run, args.runs)
        return sec, n, out
    return curve(f"mitsuba {variant}", one, ref, args, log)


def curve(name, one, ref, args, log):
    """Rows (spp, seconds, runs, mean ΔE00) and the first (spp, seconds) under each threshold."""
    rows, reached, spp = [], {}, 1
    while spp <= args.max_spp:
        sec, n, out = one(spp)
        d = diff(ref, out)
        rows.append({"spp": spp, "seconds": sec, "runs": n, "mean_de2000": d["mean_delta_e00"],
                     "p99_de2000": d["p99_delta_e00"], "rmse": d["rmse"]})
        log(f"{name}: {spp} spp {sec:.4f} s (median of {n}) mean ΔE00 {d['mean_delta_e00']:.4f}")
        for th in args.thresholds:
            if th not in reached and d["mean_delta_e00"] <= th:
                reached[th] = (spp, sec)
        if len(reached) == len(args.thresholds) or sec > args.max_seconds:
            break
        spp *= 2
    return {"name": name, "rows": rows, "reached": {str(k): v for k, v in reached.items()}}


def table(curves, thresholds):
    lines = ["| renderer | " + " | ".join(f"ΔE00 ≤ {t}: spp, s" for t in thresholds) + " |",
             "|---|" + "---|" * len(thresholds)]
    for c in curves:
        cells = []
        for t in thresholds:
            r = c.get("reached", {}).get(str(t))
            cells.append(f"{r[0]}, {r[1]:.4f}" if r else ("failed" if "error" in c else "not reached"))
        lines.append(f"| {c['name']} | " + " | ".join(cells) + " |")
    p = next((c for c in curves if c["name"] == "prism auto"), None)
    for c in curves:
        if c is p or "error" in c:
            continue
        ratios = []
        for t in thresholds:
            a, b = (p or {}).get("reached", {}).get(str(t)), c["reached"].get(str(t))
            ratios.append(f"{b[1] / a[1]:.0f}×" if a and b else "–")
        lines.append(f"| {c['name']} / prism auto | " + " | ".join(ratios) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--ref-spp", type=int, default=256)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--max-spp", type=int, default=4096)
    ap.add_argument("--max-seconds", type=float, default=30.0)
    ap.add_argument("--thresholds", default="0.5,0.3,0.1")
    ap.add_argument("--variants", default="scalar_spectral,llvm_ad_spectral")
    ap.add_argument("--out", default=None, help="write race.json and race.md here")
    args = ap.parse_args()
    args.thresholds = [float(t) for t in args.thresholds.split(",")]
    log = lambda s: print(s, file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        ref = os.path.join(tmp, "ref.exr")
        prism_render(ref, args.res, args.ref_spp, "grid:1", seed=REF_SEED)
        log(f"reference: prism grid:1 {args.res}² {args.ref_spp} spp seed {REF_SEED}")
        curves = [prism_curve(tmp, ref, args, log)]
        for v in [v for v in args.variants.split(",") if v]:
            r = subprocess.run([sys.executable, "-c", "import mitsuba as mi, sys; mi.set_variant(sys.argv[1]);"
                                "s = mi.load_file(sys.argv[2], res=8, spp=1); mi.render(s)", v, XML],
                               capture_output=True, text=True)
            if r.returncode != 0:  # an LLVM abort would kill this process: try it in a child first
                err = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[0][:200]
                log(f"mitsuba {v}: cannot render here: {err}")
                curves.append({"name": f"mitsuba {v}", "error": err, "reached": {}})
                continue
            curves.append(mitsuba_curve(v, tmp, ref, args, log))
    md = table(curves, args.thresholds)
    print(md)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
        machine = f"{cpu}, {os.cpu_count()} logical cores"
        json.dump({"args": vars(args), "machine": machine, "curves": curves}, open(os.path.join(args.out, "race.json"), "w"), indent=1)
        open(os.path.join(args.out, "race.md"), "w").write(md + "\n")


if __name__ == "__main__":
    main()
