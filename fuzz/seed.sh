#!/usr/bin/env bash
# Seed the fuzz corpora (fuzz/corpus/<target>/, not committed) from the repository's scenes,
# fixtures and spectra, plus the committed regression corpus (tests/fuzz_corpus/<target>/).
# Run from the repository root: fuzz/seed.sh
set -euo pipefail
c=fuzz/corpus
mkdir -p $c/toml_scene $c/mitsuba_xml $c/obj_mesh $c/ply_mesh $c/spectrum_table
cp scenes/*.toml tests/fixtures/mitsuba/*.toml $c/toml_scene/
# Mitsuba: main file, a NUL byte, then the include (written as inc.xml by the harness).
inc=tests/fixtures/mitsuba/include_bsdfs.xml
for f in tests/fixtures/mitsuba/*.xml; do
    b=$(basename "$f" .xml)
    [ "$b" = include_bsdfs ] && continue
    { sed 's/include_bsdfs\.xml/inc.xml/' "$f"; printf '\0'; cat "$inc"; } > "$c/mitsuba_xml/$b"
done
# meshes: small files whole, large ones cut to their first lines (libFuzzer's -max_len cuts too)
for f in tests/fixtures/geometry/*.obj tests/fixtures/mitsuba/*.obj scenes/assets/*.obj; do
    head -c 16384 "$f" > "$c/obj_mesh/$(echo "$f" | tr / _)"
done
cp tests/fixtures/geometry/*.ply $c/ply_mesh/
for f in spectra/*/*.csv tests/fixtures/mitsuba/*.spd; do
    head -c 16384 "$f" > "$c/spectrum_table/$(echo "$f" | tr / _)"
done
for t in toml_scene mitsuba_xml obj_mesh ply_mesh spectrum_table; do
    [ -d tests/fuzz_corpus/$t ] && cp tests/fuzz_corpus/$t/* $c/$t/
done
ls $c | while read -r t; do echo "$t: $(ls $c/$t | wc -l) seeds"; done
