"""jetspin compare A B (issue 23).

- Hand computation: two synthetic statistics files (A a table, B csv) with
  known columns; the means, batch-means errors, differences and z that
  compare prints agree with the same arithmetic done here, written out
  step by step (to the 4-5 digits printed).
- Two identical runs (case 1, the same config twice): every key z = 0,
  "no difference", exit 0.
- Two settings known to differ (case 1 at 10 % higher potential): the
  potential key v differs (z infinite), "DIFFERS", exit 1.
- Ensembles (comma-separated runs): 3 synthetic realizations a side; the
  ensemble means and their errors across realizations as computed here.
- Bad input: a missing folder, a window with too few rows, an unknown
  argument: exit 2 with a message."""
import math
import os
import re

from jstest import SRC, Tally, run, tmpdir

t = Tally()
d = tmpdir("compare")

# ---- hand computation ---------------------------------------------------
rows = 40
ta = [0.01 * i for i in range(rows)]
xa = [1.0 + 0.1 * math.sin(3.0 * i) for i in range(rows)]
xb = [1.2 + 0.1 * math.cos(2.0 * i) for i in range(rows)]
na = [5.0] * rows
nb = [5.0] * rows
with open(os.path.join(d, "a.dat"), "w") as f:
    f.write("#     step      t[s]     x[cm]     n\n")
    for i in range(rows):
        f.write("%10d %.17g %.17g %.17g\n" % (i, ta[i], xa[i], na[i]))
with open(os.path.join(d, "b.csv"), "w") as f:
    f.write("step,t,x,n\n")
    for i in range(rows):
        f.write("%d,%.17g,%.17g,%.17g\n" % (i, ta[i], xb[i], nb[i]))


def batch_stats(v, lo, hi, nbatch):
    """Mean of v[lo:hi] and the error of the batch means, by hand."""
    n = hi - lo
    means = []
    for b in range(nbatch):
        r0, r1 = lo + n * b // nbatch, lo + n * (b + 1) // nbatch
        means.append(sum(v[r0:r1]) / (r1 - r0))
    mean = sum(v[lo:hi]) / n
    bm = sum(means) / nbatch
    var = sum((m - bm) ** 2 for m in means) / (nbatch - 1)
    return mean, math.sqrt(var / nbatch)


rc, out, err = run(["compare", os.path.join(d, "a.dat"), os.path.join(d, "b.csv"),
                    "--window", "0.1", "0.35", "--batches", "5"])
print(out)
t.check(rc == 1, "synthetic: exit %d, expected 1 (x differs): %s" % (rc, err))
lo = next(i for i in range(rows) if ta[i] >= 0.1 - 1e-12)  # the documented slack
hi = max(i for i in range(rows) if ta[i] <= 0.35 + 1e-12) + 1
ma, sa = batch_stats(xa, lo, hi, 5)
mb, sb = batch_stats(xb, lo, hi, 5)
se = math.sqrt(sa * sa + sb * sb)
z = (mb - ma) / se
line = re.search(r"^x\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)", out, re.M)
if t.check(line is not None, "synthetic: no line for x"):
    got = [float(v) for v in line.groups()[:7]]
    want = [ma, sa, mb, sb, mb - ma, se, z]
    names = ["mean A", "se A", "mean B", "se B", "B - A", "se", "z"]
    for g, w, name in zip(got, want, names):
        # printed with 4 (errors, z) to 10 digits: 1e-3 relative covers
        # the rounding of the printed figures
        t.check(abs(g - w) <= 1e-3 * abs(w), "synthetic x %s: %.10g, by hand %.10g" % (name, g, w))
    t.check(line.group(8) == "DIFFERS", "synthetic: x not flagged (z = %.3g)" % z)
nline = re.search(r"^n\s+.*\s(\S+)\s+same$", out, re.M)
t.check(nline is not None and float(nline.group(1)) == 0.0,
        "synthetic: equal constant columns must give z = 0 and 'same'")
t.check("compare: DIFFERS: 1 of 2 keys" in out, "synthetic: verdict line: %s" % out)

# ---- ensembles: comma-separated runs ------------------------------------
ens = {}
for side_, shift in (("A", 0.0), ("B", 0.05)):
    names = []
    for r in range(3):
        v = [2.0 + shift + 0.03 * r + 0.01 * math.sin(1.7 * i + r) for i in range(rows)]
        path = os.path.join(d, "%s%d.dat" % (side_, r))
        with open(path, "w") as f:
            f.write("#     step      t[s]     lp[cm]\n")
            for i in range(rows):
                f.write("%10d %.17g %.17g\n" % (i, ta[i], v[i]))
        names.append(path)
        ens.setdefault(side_, []).append(v)
    ens[side_ + "names"] = ",".join(names)
rc, out, err = run(["compare", ens["Anames"], ens["Bnames"], "--window", "0.2", "0.39"])
print(out)
lo = next(i for i in range(rows) if ta[i] >= 0.2 - 1e-12)
hi = max(i for i in range(rows) if ta[i] <= 0.39 + 1e-12) + 1
want = []
for side_ in ("A", "B"):
    means = [sum(v[lo:hi]) / (hi - lo) for v in ens[side_]]
    m = sum(means) / 3
    want += [m, math.sqrt(sum((x - m) ** 2 for x in means) / 2 / 3)]
se = math.sqrt(want[1] ** 2 + want[3] ** 2)
want += [want[2] - want[0], se, (want[2] - want[0]) / se]
line = re.search(r"^lp\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)", out, re.M)
if t.check(line is not None and "ensemble of 3 runs" in out, "ensembles: no line for lp"):
    got = [float(v) for v in line.groups()[:7]]
    for g, w, name in zip(got, want[:2] + want[2:4] + want[4:], ["mean A", "se A", "mean B", "se B",
                                                               "B - A", "se", "z"]):
        t.check(abs(g - w) <= 1e-3 * abs(w), "ensembles lp %s: %.10g, by hand %.10g" % (name, g, w))
    t.check((line.group(8) == "DIFFERS") == (abs(want[6]) > 3) and rc == (1 if abs(want[6]) > 3 else 0),
            "ensembles: verdict %s, exit %d for z = %.3g" % (line.group(8), rc, want[6]))

# ---- real runs -----------------------------------------------------------
CASE1 = os.path.join(SRC, "configs", "case1.ini")
# 1e-7 s steps (the config's are 1e-8): the same print rows at a tenth of
# the cost; compare reads the rows, not how they were computed
KEYS = ["--set", "output.statdat.keys=t x vx st n v", "--set", "run.timestep=1e-7"]


def case(name, extra):
    o = os.path.join(d, name)
    rc, out, err = run(["--config", CASE1, "--set", "run.output_dir=" + o] + KEYS + extra)
    t.check(rc == 0, "%s: exit %d: %s" % (name, rc, err[-500:]))
    return o


a = case("a", [])
b = case("b", [])
rc, out, err = run(["compare", a, b])
print(out)
t.check(rc == 0, "identical runs: exit %d, expected 0: %s" % (rc, err))
zs = [float(m) for m in re.findall(r"^\w+\s+\S+\s+\S+\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)\s+same$", out, re.M)]
t.check(len(zs) == 5 and all(v == 0.0 for v in zs), "identical runs: z %s, expected 5 zeros" % zs)
t.check("compare: no difference: all 5 keys" in out, "identical runs: verdict: %s" % out)

pot = None
for line in open(CASE1):
    m = re.match(r"\s*potential\s*=\s*([0-9.eE+-]+)", line)
    if m:
        pot = float(m.group(1))
c = case("c", ["--set", "field.potential=%.10g" % (1.1 * pot)])
rc, out, err = run(["compare", a, c])
print(out)
t.check(rc == 1, "potential +10 %%: exit %d, expected 1: %s" % (rc, err))  # noqa
# case 1 is one bead falling onto the collector, not a steady state: the
# batch means of x, vx, st carry its trend, so +10 % of the potential
# stays within their errors (z ~ 0.6-1.1); the applied potential v is
# constant in each run (SE 0) and differs: z infinite
t.check(re.search(r"^v\s.*\sinf\s+DIFFERS$", out, re.M) is not None, "potential +10 %: v not flagged")
t.check("compare: DIFFERS" in out, "potential +10 %%: verdict: %s" % out)

# ---- bad input -------------------------------------------------------------
for args, want in (([os.path.join(d, "none"), a], "cannot read"),
                   ([a, b, "--window", "0", "1e-9"], "fewer than the 10 batches"),
                   ([a, b, "--bogus"], "unknown or incomplete argument '--bogus'"),
                   ([a], "expected two runs")):
    rc, out, err = run(["compare"] + args)
    t.check(rc == 2 and want in err, "%s: exit %d, expected 2 with '%s': %s" % (args, rc, want, err))
t.finish()
