#!/usr/bin/env bash
# Screenshots a GLB file as three.js shows it (scripts/glb-viewer/index.html),
# with headless Chromium (Debian's `chromium`), to check what a browser sees,
# e.g. that a part stands upright (glTF's +Y up).
#
#   apt-get install -y chromium && npm install --prefix /tmp/three three
#   THREE=/tmp/three/node_modules/three scripts/screenshot-glb.sh part.glb part.png [WxH]
#
# Serves the page, the model and three.js from a temporary folder on a local
# port (python3 -m http.server), then stops the server. Exit status: 0 the
# screenshot was written, 1 it was not, 2 usage.
set -euo pipefail
if [[ $# -lt 2 || -z "${THREE:-}" ]]; then
  echo "usage: THREE=.../node_modules/three $0 MODEL.glb OUT.png [WxH]" >&2
  exit 2
fi
model="$(realpath "$1")"
out="$(realpath -m "$2")"
size="${3:-800x640}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(mktemp -d)"
profile="$(mktemp -d)"
server=""
cleanup() {
  [[ -n "$server" ]] && kill "$server" 2>/dev/null || true
  rm -rf "$root" "$profile"
}
trap cleanup EXIT
cp "$here/glb-viewer/index.html" "$root/index.html"
cp "$model" "$root/model.glb"
ln -s "$(realpath "$THREE")" "$root/three"
port=$((20000 + RANDOM % 20000))
python3 -m http.server "$port" --bind 127.0.0.1 --directory "$root" > /dev/null 2>&1 &
server=$!
for _ in $(seq 50); do
  python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/index.html')" 2> /dev/null && break
  sleep 0.1
done
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --enable-unsafe-swiftshader --use-angle=swiftshader \
  --user-data-dir="$profile" --window-size="${size/x/,}" --virtual-time-budget=10000 \
  --screenshot="$out" "http://127.0.0.1:$port/index.html" > /dev/null 2>&1 || true
if [[ -s "$out" ]]; then
  echo "wrote $out"
else
  echo "screenshot-glb: no screenshot written" >&2
  exit 1
fi
