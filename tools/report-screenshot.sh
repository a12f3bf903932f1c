#!/usr/bin/env bash
# Regenerates docs/report-first-screen.png: the first screen (1280x900) of the report in
# $1 (default out/, written by tools/run-defaults.sh or `build/tricert report --out out`),
# taken by headless Chromium with a fresh profile, then reduced to a palette PNG when
# pngquant is present (it is optional).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-out}"
[ -f "$dir/index.html" ] || { echo "report-screenshot: $dir/index.html not found (run: build/tricert report --out $dir)" >&2; exit 2; }
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
mkdir -p docs
chromium --headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run \
  --user-data-dir="$profile" --hide-scrollbars --window-size=1280,900 \
  --screenshot="$PWD/docs/report-first-screen.png" "file://$(realpath "$dir/index.html")" 2>/dev/null
if command -v pngquant >/dev/null; then pngquant --force --output docs/report-first-screen.png docs/report-first-screen.png; fi
echo "wrote docs/report-first-screen.png"
