#!/usr/bin/python3
"""`coalesce report`: the plots of a small sweep, checked as pictures.

Runs a sweep (2 methods x 3 seeds on a tiny scenario with and without drive
faults, and generated teams of 10 and 20 robots, one seed, for the scaling
curves: two sizes draw them as well as three seeds would),
then `coalesce report DIR`, and checks every PNG decodes with the expected
size and is not blank (enough pixels off the background, more than one
colour), every SVG parses as SVG, and the timeline shows the run asked for.

    report_test.py COALESCE_EXE
"""
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

TINY = """name: tiny
world: {arena: {width: 5, height: 4}}
seed: 1
duration: 2.5
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: gps, rate: 10}, {kind: odometry, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}]
robots:
  - {id: a, type: rover, pose: [1.0, 2.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 1.0, 0.0]}
  - {id: c, type: rover, pose: [1.0, 3.0, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.2, value: 10, goal: [2.0, 2.0], radius: 0.3, deadline: 3.5, needs: [{kind: gps}]}
  - {id: go2, type: navigate, arrives: 0.5, value: 10, goal: [2.0, 1.0], radius: 0.3, deadline: 3.5, needs: [{kind: gps}]}
allocation: {method: optimal}
render: {width: 64, height: 48, fov: false, sight_lines: false}
"""

EXPERIMENT = """name: report_small
scenarios:
  - {file: tiny.yaml}
  - {name: gen, seeds: [1], generate: {robots: [10, 20], obstacle_density: 0}}
methods: [optimal, vig-adams]
seeds: {first: 1, count: 3}
duration: 4
faults: [none, {name: drive, drive: {p: 0.5, window: [0.3, 1.0]}}]
"""


def check_png(path, width, height, failures):
    img = mpimg.imread(path)
    if img.shape[1] != width or (height is not None and img.shape[0] != height):
        failures.append(f"{path}: {img.shape[1]} x {img.shape[0]}, expected {width} x {height}")
    rgb = img[..., :3]
    background = rgb[0, 0]
    off = np.mean(np.any(np.abs(rgb - background) > 0.05, axis=2))
    # Axes, ticks and labels are black and grey; the data (bars, curves,
    # Gantt bars) are drawn in the methods' and outcomes' colours. An empty
    # axes frame with its labels has no saturated pixel at all.
    saturated = np.mean((rgb.max(axis=2) - rgb.min(axis=2)) > 0.25)
    if off < 0.03 or saturated < 0.005:
        failures.append(f"{path}: looks blank ({off:.3f} of pixels drawn, {saturated:.4f} in colour)")
    return off


def check_svg(path, failures):
    root = ET.parse(path).getroot()
    if not root.tag.endswith("svg") or len(list(root.iter())) < 50:
        failures.append(f"{path}: not an SVG with content")


def main():
    exe = sys.argv[1]
    t = tempfile.mkdtemp(prefix="coalesce-report-")
    failures = []
    try:
        with open(os.path.join(t, "tiny.yaml"), "w") as f:
            f.write(TINY)
        with open(os.path.join(t, "exp.yaml"), "w") as f:
            f.write(EXPERIMENT)
        out = os.path.join(t, "out")
        subprocess.run([exe, "sweep", os.path.join(t, "exp.yaml"), "--out", out, "--jobs", "2"], check=True,
                       capture_output=True)
        r = subprocess.run([exe, "report", out, "--run", "c002-s2"], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("report failed: " + r.stderr)
        plots = os.path.join(out, "plots")
        expected = {"success": (800, 480), "completion_ecdf": (800, 480), "scaling": (1200, 400),
                    "timeline_c002-s2": (1000, None)}
        for name, (w, h) in expected.items():
            for ext in ("png", "svg"):
                if not os.path.exists(os.path.join(plots, f"{name}.{ext}")):
                    failures.append(f"missing {name}.{ext}")
            if os.path.exists(os.path.join(plots, f"{name}.png")):
                check_png(os.path.join(plots, f"{name}.png"), w, h, failures)
                check_svg(os.path.join(plots, f"{name}.svg"), failures)
        svg = open(os.path.join(plots, "timeline_c002-s2.svg")).read()
        if "c002-s2" not in svg or "go2" not in svg:
            failures.append("the timeline does not name its run and tasks")
        # A folder that is not a sweep's: exit 2, nothing drawn.
        r = subprocess.run([exe, "report", t], capture_output=True, text=True)
        if r.returncode != 2 or "expected results.csv" not in r.stderr:
            failures.append(f"report on a non-sweep folder: exit {r.returncode}, {r.stderr!r}")
    except Exception as e:  # noqa: BLE001
        failures.append(f"{type(e).__name__}: {e}")
    for f in failures:
        print("FAIL:", f)
    if failures:
        print(f"report_test: kept {t}")
        return 1
    shutil.rmtree(t, ignore_errors=True)
    print("report_test: every plot decodes, has its size and is drawn")
    return 0


if __name__ == "__main__":
    sys.exit(main())
