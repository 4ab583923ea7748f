#!/usr/bin/env bash
# The 3D replay in a real browser (docs/view.md): installs Debian's chromium if it is missing
# (needs root, like tools/test-slurm.sh), writes the paper case's view.html with `frenet run
# --view` and a two-run page with `frenet view`, opens them from file:// in headless Chromium
# (Canvas 2D: no GPU needed), moves the time to several instants through the page's #probe hook
# and checks (tools/check-view.py) that the page reports no error and that the tip it computed
# from q with its own forward kinematics equals timeseries.csv's p to 1e-6 m; then takes a
# screenshot and checks it is not blank.
#   usage: tools/test-browser.sh [FRENET_BINARY] [SCREENSHOT.png]   (default: target/debug/frenet;
#          with SCREENSHOT, the paper case's replay is also saved there: docs/figures/view-paper.png)
set -euo pipefail
cd "$(dirname "$0")/.."
frenet=$(realpath "${1:-target/debug/frenet}")
shot_out=${2:-}
[ -x "$frenet" ] || { echo "test-browser: no frenet binary at $frenet (build it first)" >&2; exit 1; }
if ! command -v chromium >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "test-browser: chromium is missing and installing it needs root" >&2
    exit 1
  fi
  echo "test-browser: installing chromium (Debian)"
  apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
browse() { # browse URL ARGS…: headless Chromium with a fresh profile and no network services
  local url=$1; shift
  rm -rf "$scratch/profile"
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$scratch/profile" --window-size=1400,860 --hide-scrollbars \
    --virtual-time-budget=5000 "$@" "$url" 2>>"$scratch/chromium.log"
}

"$frenet" run --quiet --view --out "$scratch/paper"
"$frenet" run --quiet --duration 8 --set controller.kinematic.k_k=10 --out "$scratch/fast" \
  || [ $? -eq 3 ]
"$frenet" view "$scratch/paper" "$scratch/fast" --labels "paper,k_k 10" --out "$scratch/two/view.html" >/dev/null
bytes=$(stat -c %s "$scratch/paper/view.html")
echo "test-browser: the paper case's view.html: $bytes bytes"

start=$(date +%s.%N)
browse "file://$scratch/paper/view.html#probe=0,0.075,1,2.5,12.34,29.99,30" --dump-dom >"$scratch/paper.dom"
end=$(date +%s.%N)
python3 tools/check-view.py "$scratch/paper.dom" 1e-6 "$scratch/paper"
echo "test-browser: the paper page loaded, probed and dumped in $(python3 -c "print(f'{$end - $start:.2f}')") s"
browse "file://$scratch/two/view.html#probe=0,3.3,7.99,20" --dump-dom >"$scratch/two.dom"
python3 tools/check-view.py "$scratch/two.dom" 1e-6 "$scratch/paper" "$scratch/fast"
if grep -q "Uncaught" "$scratch/chromium.log"; then
  grep "Uncaught" "$scratch/chromium.log" >&2
  exit 1
fi

browse "file://$scratch/paper/view.html#t=12.34" --screenshot="$scratch/paper.png" >/dev/null
size=$(stat -c %s "$scratch/paper.png")
# A blank 1400×860 page compresses to a few kB; the drawn scene and plots to ~250 kB.
if [ "$size" -lt 60000 ]; then
  echo "test-browser: the screenshot is $size bytes: the page drew (almost) nothing" >&2
  exit 1
fi
echo "test-browser: screenshot $size bytes"
[ -n "$shot_out" ] && cp "$scratch/paper.png" "$shot_out"
echo "test-browser: ok"
