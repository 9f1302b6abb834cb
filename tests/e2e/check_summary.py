"""The end-of-run profile: on short runs (20 and 200 steps of case 1, where
the forces are timed on a sample of their calls) every share is between 0
and 100 %, and the plugins' shares add up to at most the wall time (the
first, coldest call used to be multiplied by the sampling period: shares
of 1000 % and a negative 'core and integrator')."""
import os
import re
import shutil

from jstest import SRC, Tally, run, tmpdir

t = Tally()
tmp = tmpdir("summary")
try:
    for steps in (20, 200):
        out = os.path.join(tmp, "out%d" % steps)
        code, so, se = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                            "--set", "run.final_time=%g" % (steps * 1e-8),
                            "--set", "run.print_time=1e-7",
                            "--set", "run.output_dir=" + out])
        t.check(code == 0, "%d steps: exit %d: %s" % (steps, code, se[-400:]))
        text = so + se
        t.check("Run summary" in text, "%d steps: no run summary" % steps)
        rows = re.findall(r"^  (\S.*?)\s+(?:\d+\s+)?(-?[\d.]+)\s+(-?[\d.]+)%$",
                          text.split("Run summary")[-1], re.M)
        names = [r[0] for r in rows]
        t.check(len(rows) >= 4 and names[-1] == "core and integrator",
                "%d steps: profile rows %r" % (steps, names))
        total = 0.0
        for name, sec, share in rows:
            s = float(share)
            t.check(0.0 <= s <= 100.0, "%d steps: %s has a share of %s %%" % (steps, name, share))
            if name != "core and integrator":
                total += s
        t.check(total <= 100.0 + 0.05 * len(rows),
                "%d steps: the plugins' shares add up to %.1f %%" % (steps, total))
finally:
    shutil.rmtree(tmp, ignore_errors=True)
t.finish()
