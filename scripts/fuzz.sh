#!/usr/bin/env bash
# Fuzzes the OBJ reader (alone, and against tinyobjloader) and the scene loader with
# libFuzzer for a bounded time.
# Usage: scripts/fuzz.sh [seconds per target, default 60] [targets, default: all three]
# Needs clang and its runtime (apt-get install clang libclang-rt-14-dev); CI does not.
# Seeds: the project's scenes and meshes, tests/data/fuzz/ and Debian's
# assimp-testmodels OBJ files. A crashing input is written to fuzz/crashes/; copy it
# into tests/data/fuzz/ (the regression test loads every file there).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
targets=${2:-"obj obj_differential scene"}
command -v clang++ > /dev/null || { echo "fuzz.sh: needs clang (apt-get install clang libclang-rt-14-dev)"; exit 1; }
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADECAST_FUZZ=ON \
      -DSHADECAST_BUILD_TESTS=OFF > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_obj fuzz_obj_differential fuzz_scene
mkdir -p fuzz/crashes build-fuzz/corpus-obj build-fuzz/corpus-scene
cp scenes/meshes/*.obj tests/data/fuzz/*.obj build-fuzz/corpus-obj/ 2>/dev/null || true
cp /usr/share/assimp/models/OBJ/*.obj build-fuzz/corpus-obj/ 2>/dev/null || true
cp scenes/*.json tests/data/fuzz/*.json build-fuzz/corpus-scene/ 2>/dev/null || true
# Big meshes slow the fuzzer down without finding more: keep seeds under 64 KiB.
find build-fuzz/corpus-obj -type f -size +64k -delete
for t in $targets; do
  corpus=build-fuzz/corpus-obj
  [ "$t" = scene ] && corpus=build-fuzz/corpus-scene
  echo "fuzz.sh: fuzz_$t for ${seconds}s"
  build-fuzz/fuzz/fuzz_$t -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix=fuzz/crashes/ -print_final_stats=1 "$corpus" 2>&1 | tail -12
done
