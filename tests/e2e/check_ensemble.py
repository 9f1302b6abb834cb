"""Ensembles through the sweep (issue 23): [sweep] seeds = three seeds on
two parameter points (the nozzle's perturbation phase 0 and 2 rad) of the
demo, shortened to 0.3 ms.
- ensemble.csv: one row per point with 3 realizations; each key's mean is
  the mean of the realizations' window means of summary.csv, its error the
  spread across them, sd/sqrt(K), and run_se the mean of the runs' own
  errors, all recomputed here from summary.csv.
- A realization is the plain run: case_0000's statout.dat is byte-identical
  to that of `jetspin --config` with the same phase and seed.
- `jetspin compare` of the two points as ensembles (comma-separated case
  folders, the sweep's window) gives the ensemble means of ensemble.csv.
- On 2 MPI ranks (two groups, or one group of two ranks) ensemble.csv is
  byte-identical to the serial one.
- A sweep with seeds and no swept parameter is an ensemble of one setting."""
import math
import os
import re
import shutil
import subprocess

from jstest import JETSPIN, SRC, Tally, run, tmpdir

t = Tally()
demo = open(os.path.join(SRC, "configs", "demo.ini")).read()
demo = demo.replace("final_time = 0.01", "final_time = 3e-4").replace("print_time = 1e-4", "print_time = 2e-5")
demo = demo.replace("[output.xyz]\nevery = 1e-3", "[output.xyz]\nevery = 1e-4")
KEYS = ["x", "yz", "n", "lp"]
d = tmpdir("ensemble")
ini = os.path.join(d, "ens.ini")
open(ini, "w").write("[sweep]\nnozzle.phase = 0 2\nseeds = 1 2 3\nkeys = %s\nwindow = 1e-4 3e-4\n"
                     "plot = no\noutput_dir = out\n\n" % " ".join(KEYS) + demo)
rc, out, err = run(["--config", ini], cwd=d)
t.check(rc == 0, "sweep: exit %d: %s" % (rc, err))


def csv_rows(path):
    lines = open(path).read().splitlines()
    head = lines[0].split(",")
    return [dict(zip(head, l.split(","))) for l in lines[1:]]


summ = csv_rows(os.path.join(d, "out", "summary.csv"))
ens = csv_rows(os.path.join(d, "out", "ensemble.csv"))
t.check(len(summ) == 6 and len(ens) == 2, "%d cases, %d points" % (len(summ), len(ens)))
for p, row in enumerate(ens):
    cases = summ[3 * p:3 * p + 3]
    t.check(row["realizations"] == "3", "point %d: %s realizations" % (p, row["realizations"]))
    for k in KEYS:
        means = [float(c[k + "_mean"]) for c in cases]
        m = sum(means) / 3.0
        se = math.sqrt(sum((v - m) ** 2 for v in means) / 2.0 / 3.0)
        run_se = sum(float(c[k + "_se"]) for c in cases) / 3.0
        got = [float(row[k + s]) for s in ("_mean", "_se", "_run_se")]
        # printed with 10 (mean) and 4 (errors) digits
        t.check(abs(got[0] - m) <= 1e-9 * abs(m) and abs(got[1] - se) <= 1e-3 * se + 1e-300
                and abs(got[2] - run_se) <= 1e-3 * run_se,
                "point %d %s: %s, by hand %.10g %.4g %.4g" % (p, k, got, m, se, run_se))

plain = os.path.join(d, "plain")
rc, out, err = run(["--config", os.path.join(SRC, "configs", "demo.ini"),
                    "--set", "run.final_time=3e-4", "--set", "run.print_time=2e-5",
                    "--set", "output.xyz.every=1e-4", "--set", "nozzle.phase=0",
                    "--set", "run.seed=1", "--set", "run.output_dir=" + plain])
t.check(rc == 0, "plain run: exit %d: %s" % (rc, err))
a = open(os.path.join(d, "out", "case_0000", "statout.dat"), "rb").read()
b = open(os.path.join(plain, "statout.dat"), "rb").read()
t.check(a == b and a, "realization 0 and the plain run: statout.dat differs")

cases = [os.path.join(d, "out", "case_%04d" % c) for c in range(6)]
rc, out, err = run(["compare", ",".join(cases[:3]), ",".join(cases[3:]), "--window", "1e-4", "3e-4",
                    "--batches", "2", "--keys", " ".join(KEYS)])
print(out)
t.check(rc in (0, 1) and "ensemble of 3 runs" in out, "compare of the points: exit %d: %s" % (rc, err))
for k in KEYS:
    m = re.search(r"^%s\s+(\S+)\s+\S+\s+(\S+)\s" % k, out, re.M)
    if t.check(m is not None, "compare: no line for %s" % k):
        for g, w in ((float(m.group(1)), float(ens[0][k + "_mean"])),
                     (float(m.group(2)), float(ens[1][k + "_mean"]))):
            t.check(abs(g - w) <= 1e-9 * abs(w), "compare %s: %.10g, ensemble.csv %.10g" % (k, g, w))

# the same ensemble on 2 ranks (two groups of one rank sharing the cases,
# and one group of two ranks): ensemble.csv byte for byte
code, so, _ = run(["--version"])
mpirun = shutil.which("mpirun")
if "MPI" in so and mpirun:
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    serial = open(os.path.join(d, "out", "ensemble.csv"), "rb").read()
    for per in (1, 2):
        dm = tmpdir("ensmpi")
        path = os.path.join(dm, "ens.ini")
        open(path, "w").write(open(ini).read().replace("plot = no\n", "plot = no\nranks_per_case = %d\n" % per))
        p = subprocess.run([mpirun, "-np", "2", JETSPIN, "--config", path], cwd=dm, env=env,
                           capture_output=True, text=True)
        t.check(p.returncode == 0, "2 ranks, %d per case: %s" % (per, p.stderr[-800:]))
        got = open(os.path.join(dm, "out", "ensemble.csv"), "rb").read() if p.returncode == 0 else b""
        t.check(got == serial, "ensemble.csv on 2 ranks (%d per case) differs from 1 rank" % per)
    print("ensemble.csv identical on 1 rank and on 2 ranks (2 groups, 1 group)")
else:
    print("serial build: the 2-rank comparison needs the MPI build")

only = os.path.join(d, "only.ini")
open(only, "w").write("[sweep]\nseeds = 4 5\nkeys = x n\nwindow = 1e-4 3e-4\nplot = no\n"
                      "output_dir = only\n\n" + demo)
rc, out, err = run(["--config", only], cwd=d)
rows = csv_rows(os.path.join(d, "only", "ensemble.csv")) if rc == 0 else []
t.check(rc == 0 and len(rows) == 1 and rows[0]["realizations"] == "2",
        "seeds only: exit %d, %s: %s" % (rc, rows, err))
t.finish()
