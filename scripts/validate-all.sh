#!/usr/bin/env bash
# Validates every scene in scenes/ against the OpenGL rasterizer in every mode (the
# table of docs/validation.md), then remakes that page's heat maps.
# Usage: scripts/validate-all.sh [path/to/shadecast]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/shadecast}
status=0
for scene in scenes/*.json; do
  "$bin" validate "$scene" || status=$?
  echo
done
mkdir -p docs/validation
"$bin" validate scenes/showcase.json --mode gouraud,phong,fixed --diff docs/validation/showcase.png > /dev/null || status=$?
"$bin" validate scenes/spotlight.json --mode gouraud --diff docs/validation/spotlight-gouraud.png > /dev/null || status=$?
exit $status
