"""jetspin --convert prints the INI equivalent of an input.dat: running the
INI and running the input.dat give identical output files (cases 1, 2 and
3, shortened; the rotating-field bench of issue 17, bench/rotating, with
the Lorentz force added)."""
import os
import shutil
from jstest import SRC, Tally, run, tmpdir

t = Tally()
SHORT = {"1": ["--set", "run.final_time=1e-3"],
         "2": ["--set", "run.final_time=2e-3", "--set", "run.print_time=1e-4"],
         "3": ["--set", "run.final_time=2e-4", "--set", "run.print_time=1e-5",
               "--set", "output.xyz.every=5e-5"]}
# cpu keys differ between any two runs; keep the rest of the lists
SHORT["rot"] = SHORT["3"]
STAT = {"1": "ts xs sts vxs", "2": "t x st vx n rc curc vc mfc", "3": "t x vn yz n curn curc",
        "rot": "t x y z vn yz n curn curc"}
DEVLINE = " lorentz yes\n magnetic field 0.d0 2.d3 -1.d3\n"
for case, extra in SHORT.items():
    a, b = tmpdir("conv-a"), tmpdir("conv-b")
    if case == "rot":
        text = open(os.path.join(SRC, "bench", "rotating", "input.dat")).read()
        src = os.path.join(a, "input.dat")
        open(src, "w").write(text.replace(" Finish", DEVLINE + " Finish"))
    else:
        src = os.path.join(SRC, "examples", "input-" + case, "input.dat")
        shutil.copy(src, a)
    code, ini, err = run(["--convert", src])
    t.check(code == 0, "case %s converts: %s" % (case, err))
    if case == "rot":
        for want in ("type = 3", "potential_y = 150", "[force.lorentz]", "by = 2e3",
                     "job_time = 43200", "close_time = 600"):
            t.check(want in ini, "case rot: '%s' not in the INI:\n%s" % (want, ini))
    open(os.path.join(b, "case.ini"), "w").write(ini)
    keys = ["--set", "output.statdat.keys=" + STAT[case]]
    ca, oa, ea = run(["input.dat"] + extra + keys, cwd=a)
    cb, ob, eb = run(["--config", "case.ini"] + extra + keys, cwd=b)
    t.check(ca == 0 and cb == 0, "case %s runs both ways: %s %s" % (case, ea, eb))
    files = sorted(f for f in os.listdir(a) if f != "input.dat")
    t.check(files == sorted(f for f in os.listdir(b) if f != "case.ini"),
            "case %s: the same files %s" % (case, files))
    for f in files:
        same = open(os.path.join(a, f), "rb").read() == open(os.path.join(b, f), "rb").read()
        t.check(same, "case %s: %s identical" % (case, f))
    print("case %s: %s identical both ways" % (case, ", ".join(files)))
# a value the INI reader would refuse is not converted: the refusal names the input line
d = tmpdir("convert-bad")
src = os.path.join(SRC, "examples", "input-3", "input.dat")
bad = open(src).read().replace(" print xyz 1.d-4 ", " print xyz 0.d0 ", 1)
open(os.path.join(d, "input.dat"), "w").write(bad)
line = [k for k, l in enumerate(bad.split("\n"), 1) if l.startswith(" print xyz 0.d0")][0]
code, ini, err = run(["--convert", "input.dat"], cwd=d)
t.check(code == 2 and ini == "" and ("input.dat:%d: output.xyz.every: 0 is out of range" % line) in err
        and "nothing written" in err, "--convert of 'print xyz 0.d0': %d %r %r" % (code, ini[:80], err))
t.check(os.listdir(d) == ["input.dat"], "--convert creates no file: %s" % os.listdir(d))
t.finish()
