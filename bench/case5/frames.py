#!/usr/bin/env python3
"""Bead count and mesh of a run's PDB frames (output.pdb), one line a frame.

usage: frames.py OUTDIR [RESCALE]   (RESCALE: output.pdb.rescale, default 10)

For each frameNNNNNN.pdb: the beads (nozzle excluded, and a bead held at the
nozzle, which frame files leave out), the path length, the shortest and
longest element and how many elements exceed the 0.4 cm threshold (cm), and
the beads on the collector plane x = 16 cm (frozen). Shows the bead-count
sawtooth between remeshes that the log's n samples once a print interval:
  bash bench/case5/run.sh -b build -t 0.14 -c direct -o OUT -- \\
       --set integrator.plugin=dp54 --set integrator.rtol=1e-7 \\
       --set output.checkpoint.every=0.01
  cp -r OUT OUT2 && rm OUT2/frame*
  build/jetspin --restart OUT2/checkpoint.jsck --set run.final_time=0.145 \\
       --set run.output_dir=OUT2 --set output.pdb.every=1e-4
  python3 bench/case5/frames.py OUT2"""
import glob, math, os, sys

out = sys.argv[1]
scale = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
print("%-16s %5s %8s %7s %7s %6s %s" % ("frame", "n", "lp cm", "lmin", "lmax",
                                        ">0.4", "on the plane"))
for p in sorted(glob.glob(os.path.join(out, "frame*.pdb"))):
    b = [tuple(float(l[c:c + 8]) / scale for c in (30, 38, 46))
         for l in open(p) if l.startswith("ATOM")]
    if len(b) < 2:
        continue
    L = [math.dist(b[i], b[i + 1]) for i in range(len(b) - 1)]
    on = [i for i, q in enumerate(b) if q[0] >= 16.0 - 5e-5]
    print("%-16s %5d %8.2f %7.3f %7.3f %6d %s" % (
        os.path.basename(p), len(b) - 1, sum(L), min(L), max(L),
        sum(l > 0.4005 for l in L), on if len(on) < 10 else
        "%d beads, %d..%d" % (len(on), on[0], on[-1])))
