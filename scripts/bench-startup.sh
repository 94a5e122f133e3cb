#!/usr/bin/env bash
# What a process costs before and around its pixels (issue 21): whole-process times and
# peak memory of small renders against `shadecast info` on the same scene, Python's
# render(output=...) against render(), 12 one-frame processes against one --frames
# process, and the shared libraries a render to EXR + PNG maps. Medians of N runs,
# every pair interleaved in one run, so the ratios hold on a noisy machine.
# Writes bench/results/startup.md. Usage: scripts/bench-startup.sh [build folder] [runs]
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build}" && pwd)
runs=${2:-9}
bin="$build/shadecast"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The scene of issue 21: a 2,000-triangle sphere at 64 x 36 with one light.
"$bin" mesh sphere -n 2000 -o "$work/sphere.obj" 2> /dev/null
cat > "$work/small.json" << 'EOF'
{"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 64, "height": 36},
 "objects": [{"mesh": "sphere.obj", "material": {"kd": [0.7, 0.5, 0.3], "ks": [0.4, 0.4, 0.4], "ns": 30}}],
 "lights": [{"type": "point", "position": [2, 2, 4], "color": [1, 1, 1]}]}
EOF
sed 's/"width": 64, "height": 36/"width": 640, "height": 400/; s/"objects"/"supersample": 2, "objects"/' \
  "$work/small.json" > "$work/frames.json"
python3 - "$work/cams.json" << 'EOF'
import json, math, sys
cams = [{"position": [4 * math.sin(k / 12 * 2 * math.pi), 0.5, 4 * math.cos(k / 12 * 2 * math.pi)],
         "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 640, "height": 400} for k in range(12)]
json.dump(cams, open(sys.argv[1], "w"))
EOF

# "seconds peak_kB" of one command, through GNU time.
measure() { /usr/bin/time -f "%e %M" -o "$work/t" "$@" > /dev/null 2>&1; cat "$work/t"; }
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

declare -A wall peak
record() {  # name command...
  local name=$1; shift
  read -r s kb < <(measure "$@")
  echo "$s" >> "$work/$name.s"
  echo "$kb" >> "$work/$name.kb"
}
py_render() {
  PYTHONPATH="$build/python" python3 -c "import sys, shadecast; shadecast.render(sys.argv[1], **({'output': sys.argv[2]} if len(sys.argv) > 2 else {}))" "$@"
}
twelve_processes() {
  for f in $(seq 0 11); do "$bin" render "$work/frames.json" --cameras "$work/cams.json" --frame "$f" -o "$work/a_####.exr" --quiet; done
}
for _ in $(seq "$runs"); do
  record info "$bin" info "$work/small.json"
  record render_exr_png "$bin" render "$work/small.json" -o "$work/x.exr" --preview "$work/x.png" --quiet
  record render_exr "$bin" render "$work/small.json" -o "$work/x.exr" --quiet
  record render_jpeg "$bin" render "$work/small.json" -o "$work/x.jpg" --quiet
  record py_plain py_render "$work/small.json"
  record py_output py_render "$work/small.json" "$work/p.exr"
done
for _ in $(seq 3); do
  record frames_one "$bin" render "$work/frames.json" --cameras "$work/cams.json" --frames 0:11 -o "$work/b_####.exr" --quiet
  record frames_twelve twelve_processes
done
for k in info render_exr_png render_exr render_jpeg py_plain py_output frames_one frames_twelve; do
  wall[$k]=$(median < "$work/$k.s")
  peak[$k]=$(median < "$work/$k.kb")
done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
mb() { awk -v k="$1" 'BEGIN {printf "%.1f", k / 1024}'; }
# The shared objects the dynamic loader maps for a render to EXR + PNG (the executable excluded).
libs() { LD_DEBUG=files "$@" 2>&1 > /dev/null | grep -c "calling init:" || true; }
libs_exr_png=$(libs "$bin" render "$work/small.json" -o "$work/x.exr" --preview "$work/x.png" --quiet)
libs_jpeg=$(libs "$bin" render "$work/small.json" -o "$work/x.jpg" --quiet)

{
  echo "\`scripts/bench-startup.sh\` (commit $(git rev-parse --short HEAD), $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores,"
  echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end; medians of $runs runs, 3 for the frame sequences)."
  echo
  echo "| target | required | measured | met |"
  echo "|---|---|---|---|"
  r=$(ratio "${wall[render_exr_png]}" "${wall[info]}")
  echo "| 2,000-triangle sphere, 64x36, EXR + \`--preview\` PNG: process / \`shadecast info\` process | <= 4x | ${r}x (${wall[render_exr_png]} / ${wall[info]} s) | $(awk -v r="$r" 'BEGIN {print (r <= 4) ? "yes" : "**no**"}') |"
  echo "| the same render's peak memory | <= 40 MB | $(mb "${peak[render_exr_png]}") MB | $(awk -v k="${peak[render_exr_png]}" 'BEGIN {print (k <= 40 * 1024) ? "yes" : "**no**"}') |"
  r=$(ratio "${wall[py_output]}" "${wall[py_plain]}")
  echo "| fresh \`python3 -c \"import shadecast; shadecast.render(S, output='x.exr')\"\` / the same without \`output=\` | <= 1.5x | ${r}x (${wall[py_output]} / ${wall[py_plain]} s) | $(awk -v r="$r" 'BEGIN {print (r <= 1.5) ? "yes" : "**no**"}') |"
  r=$(ratio "${wall[frames_twelve]}" "${wall[frames_one]}")
  echo "| 12 \`--frame N\` processes (640x400, supersample 2) / one \`--frames 0:11\` process | <= 2x | ${r}x (${wall[frames_twelve]} / ${wall[frames_one]} s) | $(awk -v r="$r" 'BEGIN {print (r <= 2) ? "yes" : "**no**"}') |"
  echo "| shared libraries mapped by a render to EXR + PNG (the loader's \`calling init\` lines) | <= 40 | $libs_exr_png | $( [ "$libs_exr_png" -le 40 ] && echo yes || echo '**no**') |"
  echo
  echo "For comparison, in the same run: a render to JPEG (which loads the image plugin,"
  echo "OpenImageIO) took ${wall[render_jpeg]} s and $(mb "${peak[render_jpeg]}") MB and mapped $libs_jpeg libraries; to EXR alone"
  echo "${wall[render_exr]} s and $(mb "${peak[render_exr]}") MB; \`shadecast info\` peaks at $(mb "${peak[info]}") MB, Python without"
  echo "\`output=\` at $(mb "${peak[py_plain]}") MB and with it at $(mb "${peak[py_output]}") MB."
} > bench/results/startup.md
cat bench/results/startup.md
