#!/usr/bin/env python3
"""The jets' paths in flight from an xyz trajectory of several jets (the
plain xyz output, frames padded to maxnum with beads at the origin; each
jet's chain runs from its leading bead to its nozzle, the nozzle at x = 0).

    python3 bench/multijet/paths.py TRAJ K [H [T1,T2,... OUTPREFIX]]

prints per frame and jet: beads, path length lp (cm), reach (the largest
distance of a bead from its nozzle, at least the nozzle-collector distance
H, default 16 cm: the run-away guard's gap, docs/model.md), lp/H and
lp/reach; with frame times T1,T2,... writes OUTPREFIX<T in ms>.dat, the
beads of each jet as a gnuplot block (x y z jet), for hex7_paths.gp.
"""
import math
import sys

traj, K = sys.argv[1], int(sys.argv[2])
H = float(sys.argv[3]) if len(sys.argv) > 3 else 16.0
want = [float(v) for v in sys.argv[4].split(",")] if len(sys.argv) > 5 else []
prefix = sys.argv[5] if len(sys.argv) > 5 else None


def frames(path):
    with open(path) as f:
        while True:
            head = f.readline()
            if not head.strip():
                return
            n = int(head)
            t = float(f.readline().split()[3])
            pts = [tuple(map(float, f.readline().split()[1:4])) for _ in range(n)]
            chains, cur = [], []
            for p in pts:
                cur.append(p)
                if p[0] == 0.0:  # a nozzle closes its jet's chain
                    chains.append(cur)
                    cur = []
                if len(chains) == K:
                    break
            yield t, chains


print("# t_s  then per jet: beads lp_cm reach_cm lp/H lp/reach")
for t, chains in frames(traj):
    cols = []
    for c in chains:
        lp = sum(math.dist(c[m], c[m + 1]) for m in range(len(c) - 1))
        reach = max([H] + [math.dist(p, c[-1]) for p in c])
        cols.append("%4d %7.1f %6.2f %6.2f %6.2f" % (len(c), lp, reach, lp / H, lp / reach))
    print("%.4f  %s" % (t, "  ".join(cols)))
    for w in want:
        if abs(t - w) < 1e-9:
            with open("%s%g.dat" % (prefix, round(w * 1e3, 3)), "w") as f:
                for k, c in enumerate(chains):
                    for p in c:
                        f.write("%g %g %g %d\n" % (p[0], p[1], p[2], k + 1))
                    f.write("\n\n")
