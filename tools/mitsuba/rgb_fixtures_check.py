#!/usr/bin/env python3
"""prism `--spectral rgb` against Mitsuba 3.9.1 `scalar_rgb` on the Mitsuba fixtures.

Every `tests/fixtures/mitsuba/<name>.xml` given (default: all) is rendered by Mitsuba in
`scalar_rgb` at --mi-spp samples per pixel and by prism through its Mitsuba reader at --spp, in
`rgb` and, for scale, `auto`; the two prism images are compared with Mitsuba's by `prism diff`
(conventions §5: lit ΔE00 mean and p99). Nothing is written to the repository (a temporary
folder holds the images). Scenes Mitsuba cannot render in an RGB variant (a `blackbody`
emitter: "not implemented for non-spectral modes") are reported and skipped.

Run from the repository root after `cargo build --release`:

    python3 tools/mitsuba/rgb_fixtures_check.py [--spp 64] [--mi-spp 256] [names ...]
"""
import argparse
import glob
import json
import os
import subprocess
import tempfile

import numpy as np

D = os.path.join("tests", "fixtures", "mitsuba")
PRISM = os.path.join("target", "release", "prism")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--mi-spp", type=int, default=256)
    ap.add_argument("names", nargs="*")
    args = ap.parse_args()
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    names = args.names or sorted(
        os.path.basename(p)[:-4] for p in glob.glob(os.path.join(D, "*.xml")) if not p.endswith("include_bsdfs.xml")
    )
    tmp = tempfile.mkdtemp(prefix="rgb_fixtures_")
    print(f"prism {args.spp} spp vs Mitsuba scalar_rgb {args.mi_spp} spp: lit ΔE00")
    for name in names:
        xml = os.path.join(D, f"{name}.xml")
        try:
            img = np.array(mi.render(mi.load_file(xml, spp=str(args.mi_spp)), spp=args.mi_spp), dtype=np.float32)
        except Exception as e:  # Mitsuba's own refusal (e.g. blackbody in an RGB variant)
            print(f"  {name:20} skipped: Mitsuba: {str(e).splitlines()[0][:120]}")
            continue
        ref = os.path.join(tmp, f"{name}_mitsuba.exr")
        mi.Bitmap(img[..., :3]).write(ref)
        row = []
        for mode in ("rgb", "auto"):
            out = os.path.join(tmp, f"{name}_{mode}.exr")
            cmd = [PRISM, "render", xml, "-o", out, "-D", f"spp={args.spp}", "--spp", str(args.spp)]
            r = subprocess.run(cmd + ["--spectral", mode, "--quiet"], capture_output=True, text=True)
            if r.returncode:
                row.append(f"{mode}: prism failed: {r.stderr.strip()[:120]}")
                continue
            d = json.loads(subprocess.run([PRISM, "diff", ref, out, "--json"], check=True, capture_output=True,
                                          text=True).stdout)
            row.append(f"{mode} mean {d['mean_delta_e00']:.4f} p99 {d['p99_delta_e00']:.4f}")
        print(f"  {name:20} " + " | ".join(row))


if __name__ == "__main__":
    main()
