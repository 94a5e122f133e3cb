#!/usr/bin/env bash
# Remakes docs/gallery/: for every scene in scenes/, its sheet of shading modes, its
# ambient | diffuse | specular | final split, and its error against Phong at 4x4
# supersampling. Usage: scripts/make-gallery.sh [path/to/shadecast]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/shadecast}
out=docs/gallery
mkdir -p "$out"
for scene in scenes/*.json; do
  name=$(basename "$scene" .json)
  "$bin" sheet "$scene" --width 256 -o "$out/$name-modes.png" > /dev/null
  "$bin" sheet "$scene" --width 256 --terms -o "$out/$name-terms.png" > /dev/null
  "$bin" sheet "$scene" --width 256 --error -o "$out/$name-error.png" > /dev/null
  echo "made $out/$name-{modes,terms,error}.png"
done
