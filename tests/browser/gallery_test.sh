#!/usr/bin/env bash
# Gallery.RendersInChromium: `batch DIR -o OUT --gallery` on the project's clips (one of them
# broken), then headless Chromium (Debian's `chromium`) loads OUT/index.html from file:// and the
# test asserts on the DOM after the page's script ran: every clip shown, the broken one with its
# error, no broken image (the page counts them on <body>), and the filter in the address hiding
# what does not match. A screenshot is left in the build tree (test_output/gallery.png) to look
# at. Skips (77) when chromium is not installed, unless MOCAP_REQUIRE_BROWSER=1 (CI).
# Usage: gallery_test.sh MOCAP_RENDER DATA_DIR SCRATCH_DIR SCREENSHOT
set -euo pipefail
binary=$1 data=$2 scratch=$3 screenshot=$4

source "$(dirname "${BASH_SOURCE[0]}")/chromium.sh"
require_chromium

rm -rf "$scratch" && mkdir -p "$scratch/in/s01" "$scratch/in/s02"
cp "$data/skeleton.asf" "$data/throw.amc" "$scratch/in/"
cp "$data/skeleton.asf" "$data/run.amc" "$scratch/in/s01/"
cp "$data/skeleton.asf" "$scratch/in/s02/"
printf ':FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0\n' > "$scratch/in/s02/broken.amc"
status=0
"$binary" batch "$scratch/in" -o "$scratch/out" --gallery -q --width 320 --height 180 || status=$?
[ "$status" = 7 ] || { echo "FAIL: batch exited $status (expected 7: one clip is broken)" >&2; exit 1; }

page="file://$scratch/out/index.html"
browse --dump-dom "$page" > "$scratch/dom.html"

has() { grep -q -- "$1" "$scratch/dom.html" || fail "the page does not show: $1"; }
has '<body data-images="2" data-broken="0"'
has '<b>throw.mp4</b>'
has '<b>run.mp4</b>'
has '<b>broken.mp4</b>'
has 'failed: .*broken.amc:4:'
has '<h2>s01</h2>'
[ "$(grep -o '<figure' "$scratch/dom.html" | wc -l)" = 3 ] || fail "expected 3 clips on the page"

# The filter, from the address: only s01's clip stays visible.
browse --dump-dom "$page#q=run" > "$scratch/filtered.html"
grep -q '<span id="shown">1</span>' "$scratch/filtered.html" || fail "the filter 'run' shows not 1 clip"
[ "$(grep -o '<figure class="clip[a-z ]* hidden"' "$scratch/filtered.html" | wc -l)" = 2 ] ||
    fail "the filter 'run' does not hide the other two clips"

mkdir -p "$(dirname "$screenshot")"
browse --screenshot="$screenshot" "$page" >/dev/null
[ -s "$screenshot" ] || fail "no screenshot"
echo "gallery: 3 clips shown (1 failed), 2 posters loaded, none broken; screenshot $screenshot"
