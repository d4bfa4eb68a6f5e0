#!/bin/sh
# The committed demo data equals what data/generator/generate.py makes, byte for byte.
# Usage: check_generated.sh PYTHON SOURCE_DIR SCRATCH_DIR
set -eu
python="$1"; src="$2"; out="$3"
rm -rf "$out"; mkdir -p "$out"
"$python" "$src/data/generator/generate.py" --out "$out" >/dev/null
status=0
for f in skeleton.asf run.amc throw.amc; do
    if ! cmp -s "$out/$f" "$src/data/$f"; then
        echo "data/$f differs from what data/generator/generate.py writes; regenerate it" >&2
        status=1
    fi
done
[ "$status" -eq 0 ] && echo "data/ matches the generator"
exit "$status"
