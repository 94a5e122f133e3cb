#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs everything shadecast builds and tests with, from Debian 12's own packages.
# Run as root or with sudo available. Safe to run again.
#   --check: install nothing; exit 1 listing what is missing (the docs test runs the
#            README's set-up line this way, tests/test_docs.py).
set -euo pipefail

packages=(
  # toolchain
  g++ cmake make pkg-config
  # libraries, each found by CMake's find_package
  libembree-dev libopenimageio-dev libtinyobjloader-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev catch2 libfast-float-dev
  # EXR and the PNG preview, written by the core itself (OpenImageIO only in the plugin)
  libopenexr-dev libpng-dev
  # the rasterizer validation: OpenGL 4.5 through EGL (headless Mesa, llvmpipe)
  libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  # oiiotool / iinfo, to look at and assemble EXR files
  openimageio-tools
  # the font `shadecast sheet` labels its panels with (OpenImageIO's render_text)
  fonts-dejavu-core
  # the error-against-time plot (scripts/bench.sh)
  gnuplot-nox
  # OBJ files nobody here wrote (good, odd and malformed), for tests/test_foreign_inputs.cpp
  assimp-testmodels
  # SHA-256 of the inputs every EXR records (base/content_hash.h): GNU Nettle
  nettle-dev
  # the render farms tests/farm/ drives: a one-node Slurm cluster, GNU parallel;
  # exrheader, to read the provenance attributes
  slurm-wlm munge parallel openexr
  # the Python module (pybind11, numpy) and its tests (OpenImageIO's Python module reads
  # the EXRs; jsonschema checks the scenes against docs/scene.schema.json)
  pybind11-dev python3-dev python3-numpy python3-openimageio python3-jsonschema
  # the Python stub's type check (tests/test_python_types.py)
  mypy
  # the .deb: its man page made from --help, and Debian's own check of the package
  help2man lintian
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  echo "install-deps: missing ${missing[*]}" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
