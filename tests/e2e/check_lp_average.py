"""The time average of lp with adaptive steps (issue 21's measured bug):
the path length is averaged over what happened in each step, before the
collector removed beads at the step's end, so the mean does not depend on
the step size. Case 3 to 0.02 s with dp54 at rtol 1e-6, free steps (up to
about 1.2e-5 s) against steps capped at 1e-6 s: the interval means of lp
at 0.015 and 0.02 s agree to 6.1e-6 and 3.6e-6 relative (measured
2026-12-21); averaging lp after the events, as before, erred by about
-30..-46 per second of step size (about -4e-4 here). The tolerance is 10x
the achieved 6.1e-6."""
from jstest import SRC, Tally, run, tmpdir
import os

TOL = 6e-5
t = Tally()
CASE = os.path.join(SRC, "configs", "case3.ini")
COMMON = ["--config", CASE, "--set", "run.final_time=0.02", "--set", "run.print_time=0.005",
          "--set", "integrator.plugin=dp54", "--set", "integrator.rtol=1e-6",
          "--set", "integrator.atol=1e-9", "--set", "output.log.keys=t n lp"]


def rows(extra):
    d = tmpdir("lpavg")
    code, out, err = run(COMMON + ["--set", "run.output_dir=" + d] + extra)
    t.check(code == 0, "run %s: exit %d: %s" % (extra, code, err[-500:]))
    got = {}
    for line in out.splitlines():
        s = line.split()
        if len(s) == 4 and s[0].isdigit():
            got[round(float(s[1]), 6)] = float(s[3])
    return got


free = rows([])
capped = rows(["--set", "integrator.h_max=1e-6"])
for tt in (0.015, 0.02):
    ok = tt in free and tt in capped
    if t.check(ok, "rows at t = %g s in both runs" % tt):
        e = abs(free[tt] - capped[tt]) / capped[tt]
        print("t = %g s: lp free %.10g, capped %.10g, relative difference %.2e" %
              (tt, free[tt], capped[tt], e))
        t.check(e <= TOL, "lp at %g s: %.2e > %g" % (tt, e, TOL))
t.finish()
