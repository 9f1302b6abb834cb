"""Adaptive steps that end at predicted events (issue 21, core/events.c):
case 3 to 0.01 s with he21 (rtol 1e-2) and dp54 (rtol 1e-4). Almost every
event stop is a step aimed just past the predicted event, the event is
still met on the step's dense output within the location tolerance (a
millionth of l_step), and the first step after each kind of event, sized
as the last one's controller found right, leaves few rejected steps.
Measured 2026-12-21: he21 1360 steps, 26 rejected (1.9 %), 275 of 275
stops aimed, met within 5e-7 l_step; dp54 706 steps, 2 rejected (0.28 %),
276 of 276 aimed, 5e-7 l_step. Before (events cutting the steps): no stop
aimed, 5.2 % (he21) and 5.9 % (dp54, on case 3 to 0.05 s) of the steps
rejected, mostly the first after an insertion. Limits: the aimed share at
least 0.9, rejections at most 4 % (he21, 2x the achieved) and 1 % (dp54,
3.6x), the distance at a stop at most 1e-6 l_step (the location's
tolerance; the stops aim at half of it)."""
import os
import re

from jstest import SRC, Tally, run, tmpdir

t = Tally()
CASE = os.path.join(SRC, "configs", "case3.ini")
for plugin, rtol, rej_max in (("he21", 1e-2, 0.04), ("dp54", 1e-4, 0.01)):
    d = tmpdir("evpred")
    code, out, err = run(["--config", CASE, "--set", "run.output_dir=" + d,
                          "--set", "run.final_time=0.01", "--set", "run.print_time=0.01",
                          "--set", "output.xyz.every=0.01",
                          "--set", "integrator.plugin=" + plugin,
                          "--set", "integrator.rtol=%g" % rtol,
                          "--set", "integrator.atol=%g" % (rtol * 1e-3)])
    if not t.check(code == 0, "%s: exit %d: %s" % (plugin, code, err[-500:])):
        continue
    m = re.search(r"steps +(\d+) accepted, (\d+) rejected", out)
    e = re.search(r"event stops +(\d+), (\d+) of them aimed at; met within (\S+) l_step", out)
    if not t.check(m and e, "%s: summary lines missing:\n%s" % (plugin, out[-1500:])):
        continue
    steps, rej = int(m.group(1)), int(m.group(2))
    stops, aimed, worst = int(e.group(1)), int(e.group(2)), float(e.group(3))
    print("%s rtol %g: %d steps, %d rejected (%.4f), %d event stops, %d aimed (%.4f), "
          "met within %.2g l_step" % (plugin, rtol, steps, rej, rej / steps, stops, aimed,
                                      aimed / stops, worst))
    t.check(stops > 100, "%s: only %d event stops" % (plugin, stops))
    t.check(aimed >= 0.9 * stops, "%s: %d of %d stops aimed" % (plugin, aimed, stops))
    t.check(0 <= worst <= 1e-6, "%s: an event met within %g l_step" % (plugin, worst))
    t.check(rej <= rej_max * steps, "%s: %d of %d steps rejected" % (plugin, rej, steps))
t.finish()
