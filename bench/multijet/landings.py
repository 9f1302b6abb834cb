#!/usr/bin/env python3
"""The deposition record of a run of several jets (deposit.csv with its jet
column) summarised per jet: landings after T0, the centroid (y, z) of the
landings and its distance from the jet's needle, the rms distance of the
landings from that centroid, and over all jets the rms distance from the
array's axis (the x axis) and the area of the convex hull of the landings.

    python3 bench/multijet/landings.py RUN_DIR T0 [T1]

RUN_DIR holds deposit.csv and the run's log (the needles' positions are
read from the `jet J  (y, z)` lines jetspin prints; run without --quiet
into RUN_DIR/run.log, or give them in RUN_DIR/needles as `y z` lines).
Lengths in cm, times in s."""
import csv
import math
import os
import re
import sys

d = sys.argv[1]
T0 = float(sys.argv[2])
T1 = float(sys.argv[3]) if len(sys.argv) > 3 else float("inf")
needles = []
if os.path.exists(os.path.join(d, "needles")):
    needles = [tuple(map(float, l.split())) for l in open(os.path.join(d, "needles")) if l.strip()]
else:
    for m in re.finditer(r"jet (\d+)  \(([-\d.e+]+), ([-\d.e+]+)\)", open(os.path.join(d, "run.log")).read()):
        needles.append((float(m.group(2)), float(m.group(3))))
with open(os.path.join(d, "deposit.csv")) as f:
    r = csv.reader(l for l in f if not l.startswith("#"))
    head = next(r)
    it, iy, iz, ij = (head.index(k) for k in ("t_s", "y_cm", "z_cm", "jet"))
    pts = [(int(row[ij]), float(row[iy]), float(row[iz])) for row in r
           if T0 <= float(row[it]) <= T1]


def hull_area(p):
    p = sorted(set(p))
    if len(p) < 3:
        return 0.0
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lo, hi = [], []
    for q in p:
        while len(lo) >= 2 and cross(lo[-2], lo[-1], q) <= 0:
            lo.pop()
        lo.append(q)
    for q in reversed(p):
        while len(hi) >= 2 and cross(hi[-2], hi[-1], q) <= 0:
            hi.pop()
        hi.append(q)
    h = lo[:-1] + hi[:-1]
    return 0.5 * abs(sum(h[i][0] * h[i - 1][1] - h[i - 1][0] * h[i][1] for i in range(len(h))))


print("# landings %g <= t <= %g s; lengths in cm" % (T0, T1))
print("# jet  needle_y  needle_z  landings  centroid_y  centroid_z  offset  offset_dir_deg  rms_spread")
for k, (ny, nz) in enumerate(needles):
    p = [(y, z) for j, y, z in pts if j == k + 1]
    if not p:
        print("%4d  %8.4f  %8.4f  %8d" % (k + 1, ny, nz, 0))
        continue
    cy = sum(y for y, _ in p) / len(p)
    cz = sum(z for _, z in p) / len(p)
    rms = math.sqrt(sum((y - cy) ** 2 + (z - cz) ** 2 for y, z in p) / len(p))
    off = math.hypot(cy - ny, cz - nz)
    ang = math.degrees(math.atan2(cz - nz, cy - ny))
    print("%4d  %8.4f  %8.4f  %8d  %10.4f  %10.4f  %6.3f  %14.1f  %10.4f"
          % (k + 1, ny, nz, len(p), cy, cz, off, ang, rms))
allp = [(y, z) for _, y, z in pts]
if allp:
    print("# all jets: %d landings, rms distance from the x axis %.4f cm, convex hull %.2f cm^2"
          % (len(allp), math.sqrt(sum(y * y + z * z for y, z in allp) / len(allp)), hull_area(allp)))
