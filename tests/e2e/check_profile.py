"""run.profile / --legacy 1.20|1.21: the choices in which the original's
versions differ, set together, named in the log; a version-1.21 input read
without a version is warned about; case 6 (a version-1.21 input, Kelvin-Voigt)
under the 1.21 profile against the version-1.21 log shipped with it."""
import os
import re
import shutil
from jstest import SRC, Tally, run, tmpdir

t = Tally()
inp6 = os.path.join(SRC, "examples", "input-6", "input.dat")
# the version-1.21 log (a copy of ../shared/reference/manual-examples/input-6/log.txt)
REF6 = os.path.join(SRC, "tests", "data", "log-input-6.txt")

code, so, err = run(["--convert", inp6])
t.check(code == 0 and "'print pdb frame' is a version-1.21 directive" in err and
        "--legacy 1.21" in err, "a 1.21 input without a version is warned about: %r" % err)
code, so, err = run(["--legacy", "1.21", "--convert", inp6])
t.check(code == 0 and so.startswith("[run]\nprofile = 1.21\n") and "version-1.21 directive" not in err,
        "--legacy 1.21 --convert carries the profile, no warning: %r %r" % (so[:60], err))
code, so, err = run(["--legacy", "1.21"])
t.check(code == 2 and "give the input file after it" in err, "--legacy 1.21 alone: %r" % err)
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"), "--set", "run.profile=1.22"])
t.check(code == 2 and "run.profile: '1.22' is not allowed; expected one of manual|1.20|1.21" in err,
        "a bad profile: %r" % err)


def rows(text):
    """log rows by time: {t: [t, x, st, vc, yz, n, angl, nref, rc]}"""
    out = {}
    for line in text.splitlines():
        w = line.split()
        if len(w) == 10 and w[0].isdigit():
            out[round(float(w[1]), 9)] = [float(v) for v in w[1:]]
    return out


# case 6 to 3 ms (the original's log prints every 1 ms)
d = tmpdir("profile")
text = open(inp6).read().replace("final time 0.1d0", "final time 3.d-3")
text = text.replace("print time 1.d-4", "print time 1.d-3").replace("print pdb", "!print pdb")
case6 = os.path.join(d, "input.dat")
with open(case6, "w") as f:
    f.write(text)
code, so, err = run(["--legacy", "1.21", case6], cwd=d)
t.check(code == 0, "case 6 under 1.21: %d %s" % (code, err[-500:]))
listed = re.search(r"profile 1\.21: .*\n((?:  .*\n)+)", so)
t.check(listed and "force.coulomb.softening = radius (coulomb_mts)" in listed.group(1) and
        "nozzle.drag_velocity = no (rotating)" in listed.group(1) and
        "force.viscoelastic.kv_form = original" in listed.group(1),
        "the log names the profile and lists its choices: %r" % (listed and listed.group(1)))
mine, ref = rows(so), rows(open(REF6).read())
# Relative differences achieved at 1, 2, 3 ms (build of 2026-12-16): x 3.1e-3,
# st 7.1e-3, yz 1.0e-2, angl 6.9e-3, n equal but 16 against 17 at 1 ms. With the
# manual's choices (no profile) they are 0.86, 1.0, 1.45, 0.32 and 10 beads: the
# tolerances (2x the achieved) tell the two apart. The remaining difference is
# the one docs/legacy-directives.md describes (from the first release, 5.5e-5 s).
tol = {1: 7e-3, 2: 1.5e-2, 4: 2e-2, 6: 1.4e-2}
names = {1: "x", 2: "st", 4: "yz", 6: "angl"}
for tm in (1e-3, 2e-3, 3e-3):
    a, b = mine.get(round(tm, 9)), ref.get(round(tm, 9))
    if not t.check(a and b, "row t = %g s in both logs" % tm):
        continue
    for k, tl in tol.items():
        rel = abs(a[k] - b[k]) / abs(b[k])
        t.check(rel <= tl, "t = %g s: %s %.10g against %.10g (rel %.2e > %.1e)" %
                (tm, names[k], a[k], b[k], rel, tl))
    t.check(abs(a[5] - b[5]) <= 1, "t = %g s: n %g against %g" % (tm, a[5], b[5]))
t.finish()
