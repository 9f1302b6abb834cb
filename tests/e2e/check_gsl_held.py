"""gsl_odeiv2 with a held bead (case 3: insertion at a rotating nozzle):
the GSL stages must see the nozzle's constraint, as bs32/dp54's do, or the
other beads feel a held bead that drifts through the step and the error
stops falling with the tolerance. Case 3 to 2 ms, rk8pd at rtol 1e-7 and
1e-9 against dp54 at rtol 1e-11: worst relative difference of x, yz, vn,
angl over the printed rows (x, vn, angl from their first non-zero print).
Measured: rtol 1e-7 2.5e-7, 1e-9 1.65e-7 (near the first prints, where
angl and vn are small); with the stages unconstrained (the plugin before
this fix) 1.33e-3 and 9.8e-4."""
import os
from jstest import SRC, Tally, read_table, run, tmpdir

KEYS = ("x", "yz", "vn", "angl")


def rows(plugin, rtol, method=None):
    out = tmpdir("gslheld")
    args = ["--config", os.path.join(SRC, "configs", "case3.ini"), "--quiet",
            "--set", "run.output_dir=" + out, "--set", "run.final_time=0.002",
            "--set", "run.print_time=1e-4",
            "--set", "output.statdat.keys=t " + " ".join(KEYS) + " n",
            "--set", "integrator.plugin=" + plugin,
            "--set", "integrator.rtol=%g" % rtol,
            "--set", "integrator.atol=%g" % (rtol * 1e-3)]
    if method:
        args += ["--set", "integrator.method=" + method]
    run(args, check=True)
    header, table = read_table(os.path.join(out, "statout.dat"))
    return [dict(zip(header, r)) for r in table]


def worst(a, b):
    w = 0.0
    for ra, rb in zip(a, b):
        for k in KEYS:
            if rb[k] != 0.0:
                w = max(w, abs(ra[k] - rb[k]) / abs(rb[k]))
    return w


t = Tally()
ref = rows("dp54", 1e-11)
for rtol, limit in ((1e-7, 6e-7), (1e-9, 3e-7)):
    g = rows("gsl_odeiv2", rtol, "rk8pd")
    t.check(len(g) == len(ref) and [r["n"] for r in g] == [r["n"] for r in ref],
            "rk8pd rtol %g: the same rows and bead counts as dp54" % rtol)
    w = worst(g, ref)
    print("rk8pd rtol %g: worst relative difference %.2e" % (rtol, w))
    t.check(w < limit, "rk8pd rtol %g: worst relative difference %.2e < %.0e" % (rtol, w, limit))
t.finish()
