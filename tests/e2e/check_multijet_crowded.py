"""Needles too close (issue 20, docs/model.md "Several jets"): three jets
of case 3 from needles 0.5 cm apart (configs/multijet-line3.ini with
nozzle_array.spacing = 0.5, Heun 2e-7 s). The other jets' charge ahead of
the needles cancels the uniform applied field at the outer needles (-1.06
to -1.16 V0/h along the axis from 3 ms on, summed from the frames), the
outer jets leave their needles ever more sideways (2 deg at 0.2 ms, 59 at
3 ms, 88-90 at 6.6 ms) and at 6.82 ms the first free bead of jet 3 crosses
the nozzle plane (x = -3e-8 cm). The run stops (exit 1) with a message
that names the jet, its bead counted on its own chain, the angle at which
the jet leaves its needle (measured 89.9 deg; above 60 deg the message
explains the shielding) and what to change. With the potential doubled
(60 statV) the same line runs on: its outer jets leave at 65-66 deg from
7 ms on (measured to 12 ms), so that part of the advice holds; the test
runs it to 7.5 ms, past the other's stop.
"""
import os
import re
from jstest import SRC, Tally, run, tmpdir

t = Tally()
CFG = os.path.join(SRC, "configs", "multijet-line3.ini")
COMMON = ["--config", CFG, "--quiet", "--set", "nozzle_array.spacing=0.5",
          "--set", "run.timestep=2e-7", "--set", "run.print_time=1e-3",
          "--set", "output.xyz.every=1", "--set", "output.log.keys=t x n"]

d = tmpdir("crowded")
code, out, err = run(COMMON + ["--set", "run.final_time=0.0075", "--set", "run.output_dir=" + d])
msg = err.strip().splitlines()[-1] if err.strip() else ""
t.check(code == 1, "0.5 cm: exit %d, expected 1 (unstable): %s" % (code, msg[-300:]))
m = re.search(r"instability at t = ([0-9.e-]+) s \(step \d+\): jet ([13])'s bead (\d+) of the (\d+) in "
              r"flight \(counted from the collector end\) went behind its nozzle \(x = (\S+) cm\), "
              r"(\S+) cm from its needle; jet \2 leaves its needle at ([0-9.]+) deg from the axis", msg)
t.check(m is not None, "the message names the jet, its bead on its chain and the launch angle: %r" % msg)
if m:
    ts, k, b, n = float(m.group(1)), m.group(2), int(m.group(3)), int(m.group(4))
    # measured: 6.8202 ms, jet 3, bead 96 of 97 (the first free bead), 0.0377 cm, 89.9 deg
    t.check(0.006 < ts < 0.0075, "it stops at t = %g s (measured 6.82 ms)" % ts)
    t.check(b >= n - 2, "an outer jet's first free bead (%d of %d)" % (b, n))
    t.check(float(m.group(6)) < 0.1, "next to its needle: %s cm" % m.group(6))
    t.check(float(m.group(7)) > 80.0, "the jet leaves its needle at %s deg (measured 89.9)" % m.group(7))
for part in ("pressed flat onto the needle plane", "other jets' charge",
             "outweighs the applied field", "a smaller step stops the same way",
             "nozzle_array.spacing", "higher applied potential", "jet.density_charge"):
    t.check(part in msg, "the message says %r" % part)

# the advice: a doubled potential keeps the outer jets off the plane
d = tmpdir("crowded-v60")
code, out, err = run(COMMON + ["--set", "run.final_time=0.0075", "--set", "field.potential=60",
                               "--set", "run.output_dir=" + d])
t.check(code == 0, "0.5 cm at 60 statV runs to 7.5 ms: exit %d %s" % (code, err.strip()[-300:]))
t.finish()
