#!/usr/bin/env python3
"""Samples per second of prism and Mitsuba 3 on the throughput scenes, at equal spp, in one
interleaved run (conventions §5).

Scenes (every one is a Mitsuba 3 XML that both renderers read as it is):
* copper          tests/fixtures/mitsuba/rgb_copper.xml (64 spp);
* plastic-copper  tools/bench/scenes/plastic_copper.xml (64 spp);
* copper-closeup  tools/bench/scenes/copper_closeup.xml (the copper scene at a 14° field of view:
                  the rough copper lobe in most pixels; 32 spp);
* mesh            the generated 1,310,720-triangle displaced icosphere of benches/throughput.rs
                  (4 spp), written by `cargo bench --bench throughput -- --emit DIR`.
(scenes/default.toml has no Mitsuba twin: `cargo bench --bench throughput` times it for prism.)

prism: `prism render SCENE.xml --width R --height R --spp N --stats` in its default spectral mode
(auto) on every core; its time is `seconds.render` (the pixel loop: without load, BVH, plan,
precompute and write). Mitsuba: `direct` with emitter_samples=1, bsdf_samples=0 (the XMLs say
so), the scene's multijitter sampler, `mi.render` alone after a warm-up render, every core.
Variants: scalar_spectral and scalar_rgb, and llvm_ad_spectral / llvm_ad_rgb when they work:
each LLVM variant is first tried in a child process (on some machines Dr.Jit's LLVM backend
aborts the whole process with "LLVM ERROR: Cannot select ..." under LLVM 14/15; the script
points DRJIT_LIBLLVM_PATH at an LLVM >= 16 itself, tools/drjit_llvm.py), and left out, with the
reason printed, when the child fails.

Each of --runs rounds renders every scene once with every renderer, so a change of machine
load hits all alike; the table gives medians, samples (pixels x spp) per wall second and per
wall second per core, and Mitsuba's rate over prism's.

Run from the repository root after `cargo build --release` (or name another binary in $PRISM):
    python3 tools/bench/vs_mitsuba.py [--res 256] [--runs 5] [--only copper,mesh] [--mesh-xml F]
                                      [--json out.json]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRISM = os.environ.get("PRISM", os.path.join(ROOT, "target", "release", "prism"))
SCENES = {
    "copper": (os.path.join(ROOT, "tests", "fixtures", "mitsuba", "rgb_copper.xml"), 64),
    "plastic-copper": (os.path.join(ROOT, "tools", "bench", "scenes", "plastic_copper.xml"), 64),
    "copper-closeup": (os.path.join(ROOT, "tools", "bench", "scenes", "copper_closeup.xml"), 32),
    "mesh": (None, 4),  # written into the temporary folder by the bench's --emit
}
SCALAR = ["scalar_spectral", "scalar_rgb"]
LLVM = ["llvm_ad_spectral", "llvm_ad_rgb"]

PROBE = """
import sys, numpy as np, mitsuba as mi, drjit as dr
mi.set_variant(sys.argv[1])
s = mi.load_file(sys.argv[2], res=16, spp=1)
img = mi.render(s)
dr.eval(img)
print("ok", float(np.mean(np.array(img))))  # numpy: a JIT variant's dr.mean is an array
"""


def emit_mesh(tmp):
    cmd = ["cargo", "bench", "--quiet", "--bench", "throughput", "--", "--emit", tmp]
    subprocess.run(cmd, check=True, cwd=ROOT)
    return os.path.join(tmp, "mesh.xml")


def probe(variant, xml):
    """None when `variant` renders in a child process, else the reason it does not."""
    r = subprocess.run([sys.executable, "-c", PROBE, variant, xml], capture_output=True, text=True)
    if r.returncode == 0 and "ok" in r.stdout:
        return None
    lines = [line.strip() for line in (r.stderr + r.stdout).splitlines() if line.strip()]
    errors = [line for line in lines if "ERROR" in line or "Error" in line]
    return f"exit {r.returncode}: {(errors or lines or ['no output'])[-1][:160]}"


def prism_render(xml, out, res, spp):
    stats = out + ".json"
    cmd = [PRISM, "render", xml, "-o", out, "--width", str(res), "--height", str(res), "--spp", str(spp),
           "--quiet", "--stats", stats]
    subprocess.run(cmd, check=True)
    with open(stats) as f:
        return json.load(f)["seconds"]["render"]


def mitsuba_setup(variant, xml, res, spp):
    """Load `xml` in `variant` and render it once (the warm-up); returns run() -> seconds."""
    import mitsuba as mi
    import drjit as dr

    mi.set_variant(variant)
    scene = mi.load_file(xml, res=res, spp=spp)

    def once():
        img = mi.render(scene, spp=spp)
        dr.eval(img)
        dr.sync_thread()

    once()

    def run():
        mi.set_variant(variant)
        t = time.perf_counter()
        once()
        return time.perf_counter() - t

    return run


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--res", type=int, default=256)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--only", default=None, help="comma-separated scene names")
    ap.add_argument("--mesh-xml", default=None,
                    help="an already emitted mesh.xml (default: emit one with cargo bench ... --emit)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if not os.path.exists(PRISM):
        sys.exit("build first: cargo build --release")
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import drjit_llvm  # Dr.Jit's LLVM backend needs LLVM >= 16 (see that file)

    print(f"DRJIT_LIBLLVM_PATH={drjit_llvm.ensure()}", file=sys.stderr)
    tmp = tempfile.mkdtemp(prefix="vs_mitsuba_")
    names = [n for n in SCENES if not args.only or n in args.only.split(",")]
    xmls = {n: SCENES[n][0] or args.mesh_xml or emit_mesh(tmp) for n in names}
    variants = list(SCALAR)
    skipped = {}
    for v in LLVM:
        why = probe(v, xmls[names[0]])
        if why is None:
            variants.append(v)
        else:
            skipped[v] = why
            print(f"{v}: left out, it fails in a child process ({why})")
    cores = os.cpu_count()
    report = {"command": "python3 tools/bench/vs_mitsuba.py " + " ".join(sys.argv[1:]),
              "cpus": cores, "load_start": os.getloadavg(), "res": args.res, "runs": args.runs,
              "skipped_variants": skipped, "scenes": {}}
    runners = {(n, v): mitsuba_setup(v, xmls[n], args.res, SCENES[n][1]) for n in names for v in variants}
    times = {(n, r): [] for n in names for r in ["prism auto"] + variants}
    out = os.path.join(tmp, "prism.exr")
    for _ in range(args.runs):
        for n in names:
            times[(n, "prism auto")].append(prism_render(xmls[n], out, args.res, SCENES[n][1]))
            for v in variants:
                times[(n, v)].append(runners[(n, v)]())
    report["load_end"] = os.getloadavg()
    print(f"\n{args.res}x{args.res} px, median of {args.runs} interleaved rounds, {cores} cores, "
          f"load average {report['load_start'][0]:.1f} at start, {report['load_end'][0]:.1f} at end")
    print("\n| scene | spp | renderer | seconds | Msamples/s | Msamples/s per core | × prism |")
    print("|---|---|---|---|---|---|---|")
    for n in names:
        spp = SCENES[n][1]
        samples = args.res * args.res * spp
        base = statistics.median(times[(n, "prism auto")])
        report["scenes"][n] = {"xml": os.path.relpath(xmls[n], ROOT) if n != "mesh" else "generated", "spp": spp}
        for r in ["prism auto"] + variants:
            med = statistics.median(times[(n, r)])
            rate = samples / med / 1e6
            report["scenes"][n][r] = {"median_s": med, "runs_s": times[(n, r)], "msamples_per_s": rate}
            print(f"| {n} | {spp} | {r} | {med:.3f} | {rate:.2f} | {rate / cores:.2f} | {base / med:.2f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
