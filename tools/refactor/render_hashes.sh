#!/usr/bin/env bash
# Renders every bundled scene and every Mitsuba fixture in every spectral mode (48 px wide,
# 4 spp) and writes one pixel hash per (scene, mode) to the file given (default: stdout).
# Run it before and after a refactoring and diff the two files: equal lines = bit-identical.
# The committed baseline is refreshed only after an intended change of the images (the last:
# the terminator offset on Phong-shaded meshes, docs/conventions.md), with its reason in the log.
#   tools/refactor/render_hashes.sh /tmp/after.txt && diff tools/refactor/render_hashes_before.txt /tmp/after.txt
set -euo pipefail
cd "$(dirname "$0")/../.."
# include_bsdfs.xml is a fragment that gaussian_include.xml <include>s, not a scene
scenes=(scenes/*.toml $(ls tests/fixtures/mitsuba/*.xml | grep -v include_bsdfs) tests/fixtures/mitsuba/*.toml)
# SIMD=baseline renders with the lane kernels' baseline copies (the same lines are expected)
flags=()
[ "${SIMD:-}" = baseline ] && flags+=(--simd-baseline)
cargo run --quiet --release --example render_hashes -- "${flags[@]}" "${scenes[@]}" > "${1:-/dev/stdout}"
