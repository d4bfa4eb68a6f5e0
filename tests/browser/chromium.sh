# Sourced by the browser tests: headless Chromium (Debian's `chromium`) as they run it.
# require_chromium: exits 77 (CTest's skip) when it is not installed, or fails under
# MOCAP_REQUIRE_BROWSER=1 (CI). browse ARGS...: Chromium as root, headless, nothing reaching for
# the network, a fresh profile under $scratch, window $window (default 1280,2000); its log goes
# to $scratch/chromium.log. fail TEXT: the test's failure line.
require_chromium() {
    if command -v chromium >/dev/null; then return 0; fi
    if [ "${MOCAP_REQUIRE_BROWSER:-}" = 1 ]; then
        echo "FAIL: chromium is not installed (apt-get install chromium) and MOCAP_REQUIRE_BROWSER=1" >&2
        exit 1
    fi
    echo "SKIP: chromium is not installed (apt-get install chromium)"
    exit 77
}

browse() {
    chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$scratch/profile-$RANDOM" --window-size="${window:-1280,2000}" \
        --virtual-time-budget=5000 "$@" 2>"$scratch/chromium.log"
}

fail() { echo "FAIL: $*" >&2; exit 1; }
