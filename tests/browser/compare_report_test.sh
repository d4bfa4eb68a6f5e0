#!/usr/bin/env bash
# CompareReport.RendersInChromium: two real renders of the demo throw as image sequences, one
# frame of B rendered under another sky, `compare A B --html REPORT` (a failing comparison, exit
# 1); then headless Chromium (Debian's `chromium`) loads REPORT/index.html from file:// and the
# test asserts on the DOM after the page's script ran: the verdict, the failing frame in the
# worst-frames table and as a card with its expected, actual and difference pictures, all of
# them loaded (the page counts images and broken ones on <body>), the SSIM/PSNR plot. A
# screenshot is left in the build tree (test_output/compare_report.png) to look at. Skips (77)
# when chromium is not installed, unless MOCAP_REQUIRE_BROWSER=1 (CI).
# Usage: compare_report_test.sh MOCAP_RENDER DATA_DIR SCRATCH_DIR SCREENSHOT
set -euo pipefail
binary=$1 data=$2 scratch=$3 screenshot=$4

source "$(dirname "${BASH_SOURCE[0]}")/chromium.sh"
require_chromium
window=1280,1800

rm -rf "$scratch" && mkdir -p "$scratch/a" "$scratch/b"
clip=("$data/skeleton.asf" "$data/throw.amc" --width 320 --height 180 --ball -q)
"$binary" render "${clip[@]}" --frames 50:56 -o "$scratch/a/%04d.png"
"$binary" render "${clip[@]}" --frames 50:56 -o "$scratch/b/%04d.png"
"$binary" render "${clip[@]}" --frame 53 --sky dusk -o "$scratch/b/0053.png"
status=0
"$binary" compare "$scratch/a" "$scratch/b" --html "$scratch/report" > "$scratch/compare.txt" || status=$?
[ "$status" = 1 ] || fail "compare exited $status (expected 1: frame 53 differs)"
grep -q '^  frame 53: fail: ' "$scratch/compare.txt" || fail "compare does not report frame 53"

page="file://$scratch/report/index.html"
browse --dump-dom "$page" > "$scratch/dom.html"

has() { grep -q -- "$1" "$scratch/dom.html" || fail "the page does not show: $1"; }
# Three pictures of the card (A, B, difference) and the slider's two.
has '<body data-status="fail" data-images="5" data-broken="0"'
has '>FAILURE<'
has '<a href="#e0-f3">frame 53</a>'
has 'id="e0-f3"'
has 'expected (A)'
has 'actual (B)'
has '<svg'
has 'type="range"'
[ "$(grep -o 'href="#e0-f' "$scratch/dom.html" | wc -l)" = 1 ] ||
    fail "expected one frame in the worst-frames table"

mkdir -p "$(dirname "$screenshot")"
browse --screenshot="$screenshot" "$page" >/dev/null
[ -s "$screenshot" ] || fail "no screenshot"
echo "compare report: frame 53 failing, 5 pictures loaded, none broken; screenshot $screenshot"
