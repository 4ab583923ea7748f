#!/usr/bin/env bash
# Renders the SVGs of two result directories with headless Chromium and compares the pixels
# (issue 17: a change to how figures are written must not change what a reader sees).
# Usage: tools/compare-svg-renders.sh DIR_A DIR_B   (every A/*.svg against B/<same name>.svg)
# Prints one line per figure, "same" or "DIFF"; exits 1 if any differ or is missing in B.
# Needs chromium (tools/test-browser.sh installs it) and python3. Writes only into a mktemp -d.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 DIR_A DIR_B" >&2; exit 2; }
a=$(cd "$1" && pwd)
b=$(cd "$2" && pwd)
command -v chromium >/dev/null || { echo "compare-svg-renders: chromium is missing" >&2; exit 2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
shoot() { # shoot SVG PNG W H
  timeout 60 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$scratch/profile" \
    --hide-scrollbars --window-size="$3,$4" --screenshot="$2" "file://$1" >/dev/null 2>&1
}
status=0
for f in "$a"/*.svg; do
  name=$(basename "$f")
  if [ ! -f "$b/$name" ]; then
    echo "$name: missing in $b"
    status=1
    continue
  fi
  read -r w h < <(head -c 300 "$f" | sed -nE 's/.*<svg width="([0-9]+)" height="([0-9]+)".*/\1 \2/p')
  shoot "$f" "$scratch/a.png" "$w" "$h"
  shoot "$b/$name" "$scratch/b.png" "$w" "$h"
  if python3 - "$scratch/a.png" "$scratch/b.png" <<'EOF'
import sys, zlib, struct
def pixels(path):
    # Chromium writes 8-bit RGB(A) PNGs: decode the IDAT stream and undo the row filters.
    data = open(path, "rb").read()
    pos, idat, w, h, ch = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8, "8-bit PNG expected"
            ch = {2: 3, 6: 4}[color]
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * ch, [], bytearray(w * ch)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - ch] if i >= ch else 0
            up, ul = prev[i], (prev[i - ch] if i >= ch else 0)
            if f == 1: line[i] = (line[i] + left) & 255
            elif f == 2: line[i] = (line[i] + up) & 255
            elif f == 3: line[i] = (line[i] + (left + up) // 2) & 255
            elif f == 4:
                p = left + up - ul
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else ul)) & 255
        rows.append(bytes(line))
        prev = line
    return (w, h), b"".join(rows)
sys.exit(0 if pixels(sys.argv[1]) == pixels(sys.argv[2]) else 1)
EOF
  then
    echo "$name: same"
  else
    echo "$name: DIFF"
    status=1
  fi
done
exit $status
