#!/usr/bin/env bash
# Screenshot a prism report (DIR/index.html) with headless Chromium.
#   tools/report_screenshot.sh DIR [OUT.png] [WIDTH] [HEIGHT]
# Needs `chromium` (Debian: apt-get install -y chromium). The page has no script; the
# screenshot is of the page as it opens from disk (file://), WIDTH×HEIGHT pixels
# (default 1400×9000: the whole default report).
set -euo pipefail
dir=${1:?usage: tools/report_screenshot.sh DIR [OUT.png] [WIDTH] [HEIGHT]}
out=${2:-$dir/screenshot.png}
w=${3:-1400}
h=${4:-9000}
[ -f "$dir/index.html" ] || { echo "error: $dir/index.html: no such file" >&2; exit 2; }
bin=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
[ -n "$bin" ] || { echo "error: no chromium found (apt-get install -y chromium)" >&2; exit 2; }
page="file://$(cd "$dir" && pwd)/index.html"
out_abs="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
"$bin" --headless --no-sandbox --disable-gpu --hide-scrollbars --allow-file-access-from-files \
    --screenshot="$out_abs" --window-size="$w,$h" "$page" 2>/dev/null
echo "$out_abs"
