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
src = open(inp6).read().replace("print pdb", "!print pdb")
text = src.replace("final time 0.1d0", "final time 3.d-3").replace("print time 1.d-4", "print time 1.d-3")
case6 = os.path.join(d, "input.dat")
with open(case6, "w") as f:
    f.write(text)
code, so, err = run(["--legacy", "1.21", case6], cwd=d)
t.check(code == 0, "case 6 under 1.21: %d %s" % (code, err[-500:]))
listed = re.search(r"profile 1\.21: .*\n((?:  .*\n)+)", so)
t.check(listed and "force.coulomb.softening = radius (coulomb_mts)" in listed.group(1) and
        "force.coulomb.nozzle_element = a0 (coulomb_mts)" in listed.group(1) and
        "nozzle.drag_velocity = no (rotating)" in listed.group(1) and
        "force.viscoelastic.kv_form = original" in listed.group(1),
        "the log names the profile and lists its choices: %r" % (listed and listed.group(1)))
mine, ref = rows(so), rows(open(REF6).read())


def compare(mine, ref, tols, what):
    names = {1: "x", 2: "st", 4: "yz", 6: "angl"}
    for tm, tol in tols.items():
        a, b = mine.get(round(tm, 9)), ref.get(round(tm, 9))
        if not t.check(a and b, "%s: row t = %g s in both logs" % (what, tm)):
            continue
        for k, tl in zip((1, 2, 4, 6), tol):
            rel = abs(a[k] - b[k]) / abs(b[k])
            t.check(rel <= tl, "%s, t = %g s: %s %.10g against %.10g (rel %.2e > %.1e)" %
                    (what, tm, names[k], a[k], b[k], rel, tl))
        t.check(abs(a[5] - b[5]) <= 1, "%s, t = %g s: n %g against %g" % (what, tm, a[5], b[5]))


# Against the version-1.21 log (multiple-step Coulomb on, 24 ranks). Relative
# differences achieved (x, st, yz, angl; build of 2026-12-21): 1 ms 1.9e-6,
# 9.5e-6, 2.2e-6, 3.5e-7 (n 16 against 17); 2 ms 5.0e-4, 4.1e-5, 1.2e-3,
# 7.1e-4; 3 ms 1.2e-3, 2.7e-4, 4.3e-3, 3.0e-3. Tolerances about 3x those.
# What is left after 1 ms is the original's multiple step: its own run with
# multiple step off leaves it at the first insertion after the jet outgrows
# the primary cutoff (9.5e-4 s), by as much (docs/legacy-directives.md).
# Without nozzle_element = a0 (before it was found) 1 ms gave 1.5e-3,
# 6.4e-3, 2.1e-3, 5.7e-4; with the manual's choices (no profile) 0.86, 1.0,
# 1.45, 0.32 and 10 beads.
compare(mine, ref, {1e-3: (1e-5, 5e-5, 1e-5, 2e-6), 2e-3: (1.5e-3, 2e-4, 4e-3, 2e-3),
                    3e-3: (4e-3, 1e-3, 1.3e-2, 9e-3)}, "against the 1.21 log")

# Against the original 1.21 itself with multiple step off, where it is not
# in the way: rows of its serial run (a111d48, gfortran 12 -O2, `make
# gfortran`) of this input with the four 'multiple step', 'maximum displ'
# and 'primary cutoff' lines commented out, final time 1 ms. Achieved (x,
# st, yz, angl): 0.5 ms 6.7e-8, 1.5e-7, 1.5e-7, 2.2e-7; 1 ms 5.6e-8, 1.3e-7,
# 5.4e-8, 2.2e-9, n equal. What is left is the original's curvature of
# three points that are collinear to rounding (a released bead, placed on
# the line nozzle - bead n-3), which jetspin treats as straight
# (docs/legacy-directives.md); before nozzle_element = a0, 1 ms gave 1.5e-3,
# 6.4e-3, 2.1e-3, 5.7e-4.
ORIG121_NO_MTS = {
    5e-4: [5e-4, 0.6325284129, 136608.0328, 0.0, 0.2877073861e-01, 9.0, 5.208640258, 0.0, 0.0],
    1e-3: [1e-3, 1.493353424, 130593.6288, 0.0, 0.7101997826e-01, 16.0, 5.445571520, 0.0, 0.0],
}
text = src.replace("final time 0.1d0", "final time 1.d-3").replace("print time 1.d-4", "print time 5.d-4")
for key in ("multiple step", "maximum displ", "primary cutoff"):
    text = text.replace(" " + key, " !" + key)
with open(case6, "w") as f:
    f.write(text)
code, so, err = run(["--legacy", "1.21", case6], cwd=d)
t.check(code == 0 and "coulomb_direct" in so, "case 6 under 1.21, multiple step off: %d %s" % (code, err[-500:]))
compare(rows(so), {round(k, 9): v for k, v in ORIG121_NO_MTS.items()},
        {5e-4: (5e-7, 1e-6, 1e-6, 1e-6), 1e-3: (5e-7, 1e-6, 1e-6, 1e-6)},
        "against the original 1.21 without multiple step")

# nozzle_element = a0 only where the nozzle inserts (1.21 computes the last
# element's radius when it does not): case 1 for a few steps
text = open(os.path.join(SRC, "examples", "input-1", "input.dat")).read()
text = re.sub(r"final time .*", "final time 1.d-6", text)
text = re.sub(r"print time .*", "print time 1.d-6", text)
case1 = os.path.join(d, "input.dat")
with open(case1, "w") as f:
    f.write(text)
code, so, err = run(["--legacy", "1.21", case1], cwd=d)
listed = re.search(r"profile 1\.21: .*\n((?:  .*\n)+)", so)
t.check(code == 0 and listed and "force.coulomb.softening = radius" in listed.group(1) and
        "nozzle_element" not in listed.group(1),
        "no nozzle_element without insertion: %d %r" % (code, listed and listed.group(1)))
t.finish()
