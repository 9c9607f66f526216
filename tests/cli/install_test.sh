#!/bin/bash
# The installed layout end to end: `cmake --install` into a temporary prefix, then the
# installed curvetrace renders an image, loading its image module from <prefix>/lib/curvetrace
# (the dynamic loader's trace names the file), not from the build tree.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log" 2>&1 \
  || { cat "$tmp/install.log"; exit 1; }
exe=$tmp/prefix/bin/curvetrace
module=$tmp/prefix/lib/curvetrace/curvetrace_oiio.so
[[ -x $exe ]] || { echo "not installed: $exe"; cat "$tmp/install.log"; exit 1; }
[[ -f $module ]] || { echo "not installed: $module"; cat "$tmp/install.log"; exit 1; }

cat > "$tmp/scene.json" <<'JSON'
{"camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
 "film": {"resolution": [32, 24], "spp": 1},
 "integrator": {"type": "debug", "debug": "normal"},
 "curves": [{"type": "bezier", "points": [[-1, 0, 0], [-0.3, 1, 0], [0.3, -1, 0], [1, 0, 0]], "radius": 0.1}]}
JSON
# Run from elsewhere, so that nothing relative to the working directory helps.
(cd / && env -u CURVETRACE_IMAGE_MODULE LD_DEBUG=files "$exe" render "$tmp/scene.json" \
  -o "$tmp/out.png" -q) 2> "$tmp/trace.txt" \
  || { tail -20 "$tmp/trace.txt"; exit 1; }
[[ -s $tmp/out.png ]] || { echo "no image written"; exit 1; }
grep -q "file=$module " "$tmp/trace.txt" \
  || { echo "module not loaded from $module:"; grep curvetrace_oiio "$tmp/trace.txt" | head; exit 1; }
if grep -q "file=$build/curvetrace_oiio.so" "$tmp/trace.txt"; then
  echo "the build tree's module was loaded too"; exit 1
fi
echo "ok: $exe rendered with $module"
