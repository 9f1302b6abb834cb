"""A one-nozzle [nozzle_array] is the single-jet run (issue 20): case 3
(rotating nozzle, insertion) to 2e-3 s with no array section, with
layout = list at (0, 0) and with a line of one, writes byte-identical
statout.dat and xyz trajectories (case 3 prints no cpu column)."""
import os
from jstest import SRC, Tally, run, tmpdir

T = "2e-3"
t = Tally()
base = os.path.join(SRC, "configs", "case3.ini")
extra = {
    "plain": [],
    "list": ["--set", "nozzle_array.layout=list", "--set", "nozzle_array.positions=0 0"],
    "line1": ["--set", "nozzle_array.layout=line", "--set", "nozzle_array.count=1"],
}


def files(d):
    out = {}
    for name in sorted(os.listdir(d)):
        if not name.endswith(".log") and not name.endswith(".jsck"):
            with open(os.path.join(d, name), "rb") as f:
                out[name] = f.read()
    return out


got = {}
for name, args in extra.items():
    d = tmpdir("narray-" + name)
    code, out, err = run(["--config", base, "--set", "run.final_time=" + T, "--set", "output.xyz.every=1e-4", "--set", "run.print_time=2e-4",
                          "--set", "run.output_dir=" + d, "--quiet"] + args)
    t.check(code == 0, "%s runs: %s" % (name, err[-500:]))
    got[name] = files(d)
t.check(len(got["plain"]) >= 2, "the plain run wrote statout and xyz: %s" % list(got["plain"]))
for name in ("list", "line1"):
    t.check(set(got[name]) == set(got["plain"]), "%s: the same files" % name)
    for f, data in got["plain"].items():
        t.check(got[name].get(f) == data, "%s: %s byte-identical to the single-jet run" % (name, f))
t.finish()
