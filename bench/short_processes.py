#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 34 item 5, for two shadecast builds, interleaved: a 2,000-triangle 64x36 render
against `info` of the same scene (wall and user+sys CPU, medians of R alternating runs), and
12 `--frame N` processes (640x400, supersample 2) against one `--frames 0:11`.
usage: bench/short_processes.py OLD_SHADECAST NEW_SHADECAST [R]   (makes its scenes in a temporary folder)"""
import json, math, os, resource, statistics, subprocess, sys, tempfile, time

old, new = (os.path.abspath(p) for p in sys.argv[1:3])
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 40
work = tempfile.mkdtemp()
os.chdir(work)
subprocess.run([new, "mesh", "sphere", "-n", "2000", "-o", "small.obj"], check=True, stdout=subprocess.DEVNULL)
lights = [{"type": "point", "position": [3, 4, 5], "color": [0.9, 0.85, 0.8], "attenuation": [1, 0.02, 0]},
          {"type": "directional", "direction": [-1, -0.5, -1], "color": [0.25, 0.25, 0.3]},
          {"type": "spot", "position": [-1, 5, 2], "direction": [0.2, -1, -0.4], "cutoff_deg": 35, "exponent": 6,
           "color": [0.8, 0.7, 0.5]}]
def scene(w, h):
    return {"camera": {"position": [0, 0, 2.45], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": w,
                       "height": h}, "ambient": [0.05, 0.05, 0.05], "lights": lights,
            "objects": [{"mesh": "small.obj", "material": {"ka": [1, 1, 1], "kd": [0.7, 0.3, 0.2],
                                                           "ks": [0.5, 0.5, 0.5], "ns": 50}}]}
json.dump(scene(64, 36), open("small.json", "w"))
json.dump(scene(640, 400), open("seq.json", "w"))
json.dump([{"position": [2.45 * math.sin(i * 0.5), 0.3, 2.45 * math.cos(i * 0.5)], "look_at": [0, 0, 0],
            "up": [0, 1, 0], "fov_y": 45, "width": 640, "height": 400} for i in range(12)], open("cams.json", "w"))

def run(args):  # wall ms, user+sys ms of the child
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(args, stdout=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall * 1e3, (r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime) * 1e3

small = {"render": ["render", "small.json", "-o", "s.exr", "--quiet"], "info": ["info", "small.json"]}
got = {}
for _ in range(repeats):
    for tag, exe in (("old", old), ("new", new)):
        for name, args in small.items():
            got.setdefault((tag, name), []).append(run([exe] + args))
for tag in ("old", "new"):
    med = {n: [statistics.median(x[i] for x in got[(tag, n)]) for i in (0, 1)] for n in small}
    print(f"{tag}: render {med['render'][0]:.1f} ms ({med['render'][1]:.1f} CPU), info {med['info'][0]:.1f} ms "
          f"({med['info'][1]:.1f} CPU); render / info: wall {med['render'][0] / med['info'][0]:.2f}, "
          f"CPU {med['render'][1] / med['info'][1]:.2f}")

seq = ["render", "seq.json", "--cameras", "cams.json", "--supersample", "2", "--quiet"]
# Wall and CPU (user+sys: less moved by other sessions' load on a shared machine).
for _ in range(3):
    for tag, exe in (("old", old), ("new", new)):
        many = [sum(x) for x in zip(*(run([exe] + seq + ["--frame", str(f), "-o", "f_#.exr"]) for f in range(12)))]
        one = run([exe] + seq + ["--frames", "0:11", "-o", "g_#.exr"])
        print(f"{tag}: 12 x --frame {many[0] / 1e3:.2f} s ({many[1] / 1e3:.2f} CPU), one --frames 0:11 "
              f"{one[0] / 1e3:.2f} s ({one[1] / 1e3:.2f} CPU), ratio {many[0] / one[0]:.2f} (CPU {many[1] / one[1]:.2f})")
