"""Mirror images (issue 20, docs/model.md "Several jets").

Two jets of case 3 from needles at y = -0.5 and +0.5 cm, the second the
mirror image of the first across the plane y = 0 ([nozzle_array] mirror = y,
tests/data/multijet-mirror.ini: the same drawn phase, the second nozzle's
displacement the first's with y negated, turning the other way), stay
mirror images, (x, y, z) -> (x, -y, z), to 1e-12 relative over 5 ms
(frames every 0.5 ms, at their resolution of 1e-13 cm, about 6e-15 of the
largest coordinate). Achieved: 0 at every frame, with the Coulomb sum's
jet-symmetric order (coulomb_direct jet_sum = symmetric, the default).

The tolerance can fail: with the old order (jet_sum = merged: the beads of
both jets summed as one chain, so the two jets' sums differ by rounding)
the same pair differs by more than 1e-12 by 2 ms (measured: 0, 9.9e-14,
3.8e-12, 3.5e-10 at 0.5, 1, 1.5, 2 ms, and 3.2e-5 at 5 ms; the whipping
instability amplifies the rounding about 100-fold per 0.5 ms), so that run
stops at 2 ms.
"""
import glob
import os
import re
from jstest import SRC, Tally, run, tmpdir

t = Tally()
CFG = os.path.join(SRC, "tests", "data", "multijet-mirror.ini")
TOL = 1e-12


def frames(d):
    out = []
    for fn in sorted(glob.glob(os.path.join(d, "frame*.xyz"))):
        lines = open(fn).read().split("\n")
        n = int(lines[0])
        out.append([[float(v) for v in re.findall(r"-?\d+\.\d{5}", l)] for l in lines[2:2 + n]])
    return out


def asymmetry(P):
    h = len(P) // 2
    A, B = P[:h], P[h:]
    big = max(abs(c) for p in P for c in p)
    return max(max(abs(a[0] - b[0]), abs(a[1] + b[1]), abs(a[2] - b[2])) for a, b in zip(A, B)) / big


worst = {}
for order, t_end, nframes in (("symmetric", "5e-3", 10), ("merged", "2e-3", 4)):
    d = tmpdir("mj-mirror-" + order)
    code, out, err = run(["--config", CFG, "--set", "force.coulomb.jet_sum=" + order,
                          "--set", "run.final_time=" + t_end, "--set", "run.output_dir=" + d, "--quiet"])
    t.check(code == 0, "the mirrored pair runs (%s): %s" % (order, err[-800:]))
    fr = frames(d)
    t.check(len(fr) == nframes, "%s: %d frames (every 0.5 ms): %d" % (order, nframes, len(fr)))
    es = []
    for k, P in enumerate(fr):
        h = len(P) // 2
        t.check(len(P) % 2 == 0 and h > 1, "%s frame %d: two chains of equal length" % (order, k + 1))
        es.append(asymmetry(P))
    print("%s: mirror asymmetry every 0.5 ms: %s" % (order, " ".join("%.1e" % e for e in es)))
    worst[order] = max(es) if es else float("inf")
    if fr and order == "symmetric":
        # not trivially: the jets have left the plane z = 0 of their needles
        zmax = max(abs(p[2]) for p in fr[-1]) / 1e8
        print("max |z| at 5 ms: %.3g cm" % zmax)
        t.check(zmax > 1e-3, "the jets whip out of the plane z = 0 (%.3g cm)" % zmax)
t.check(worst["symmetric"] <= TOL, "jet_sum = symmetric: mirror images to %g over 5 ms (%.2e)"
        % (TOL, worst["symmetric"]))
t.check(worst["merged"] > TOL, "jet_sum = merged breaks it beyond %g by 2 ms (%.2e): the check can fail"
        % (TOL, worst["merged"]))
t.finish()
