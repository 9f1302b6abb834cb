"""Per-bead state a plugin owns (ABI 2): decay_tracer, built outside the
tree, declares an integrated extensive tracer (dc/dt = -k c), an integrated
intensive age (da/dt = 1) and a carried tag. On a jet that inserts beads at
the nozzle and removes them at the collector, c = c0 exp(-k a) holds on
every bead to the integrator's accuracy (RK4, DP54, Platen); the tag stays
exactly 1; with the Akima remesher on, the run continues bit for bit from a
checkpoint and 1, 2 and 3 MPI ranks write the same bytes."""
import math
import os
import re
import shutil
import subprocess
from jstest import BIN, JETSPIN, SRC, Tally, run, tmpdir

t = Tally()
work = tmpdir("beads")
so = os.path.join(work, "decay_tracer.so")
cc = os.environ.get("JS_CC", "cc")
p = subprocess.run([cc, "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared",
                    "-fvisibility=hidden", "-I", os.path.join(SRC, "include"),
                    "-I", os.path.join(BIN, "include"),
                    os.path.join(SRC, "tests", "oot", "decay_tracer.c"), "-o", so],
                   capture_output=True, text=True)
t.check(p.returncode == 0, "out-of-tree build: %s" % p.stderr)

K = 1e4  # s^-1
T = 2e-3  # s
# the demo's jet over a 0.3 cm gap: beads are inserted and collected in 2 ms
BASE = ["--config", os.path.join(SRC, "configs", "demo.ini"),
        "--set", "run.load=" + so, "--set", "force.tracer.plugin=decay_tracer",
        "--set", "force.tracer.rate=%g" % K, "--set", "run.final_time=%g" % T,
        "--set", "jet.collector_distance=0.3", "--set", "field.potential=2.25",
        "--set", "output.statdat.keys=t n nref tracer age tag",
        "--set", "output.vtk.every=%g" % T, "--set", "output.extxyz.every=5e-4"]


def last_frame(out):
    """tracer, age and tag of the last VTK frame (12 digits)."""
    frames = sorted(f for f in os.listdir(out) if f.endswith(".vtp"))
    text = open(os.path.join(out, frames[-1])).read()
    cols = {}
    for name in ("tracer", "age", "tag"):
        m = re.search(r'Name="%s" format="ascii">([^<]*)<' % name, text)
        cols[name] = [float(v) for v in m.group(1).split()] if m else []
    return cols


def removed(log):
    m = re.search(r"(\d+) removed", log)
    return int(m.group(1)) if m else 0


def case(name, extra):
    out = os.path.join(work, name)
    code, so_out, err = run(BASE + ["--set", "run.output_dir=" + out] + extra)
    t.check(code == 0, "%s: exit %d: %s" % (name, code, err[-800:]))
    return out, so_out


# exactness: the largest relative error of c against c0 exp(-k a)
# (measured: rk4 3.6e-12, the rounding of the summed age; dp54 1.4e-11;
# platen 6.4e-9, its second order: (k dt)^2 k a / 12 = 3.2e-9)
LIMIT = {"rk4": 3e-11, "dp54": 1e-10, "platen": 5e-8}
for integ, extra in (("rk4", ["--set", "integrator.plugin=rk4"]),
                     ("dp54", ["--set", "integrator.plugin=dp54", "--set", "integrator.rtol=1e-8"]),
                     ("platen", ["--set", "integrator.plugin=platen"])):
    out, log = case(integ, extra)
    c = last_frame(out)
    n = len(c["tracer"])
    err = max(abs(ci / math.exp(-K * ai) - 1.0) for ci, ai in zip(c["tracer"], c["age"])) if n else 1.0
    print("%s: %d beads, %d removed, max relative error of c %.2e, ages up to %.3g s"
          % (integ, n, removed(log), err, max(c["age"]) if n else 0))
    t.check(n > 3 and removed(log) > 0, "%s: beads inserted and removed" % integ)
    t.check(err < LIMIT[integ], "%s: c off exp(-k a) by %.2e" % (integ, err))
    t.check(all(v == 1.0 for v in c["tag"]), "%s: the carried tag stayed 1" % integ)

# the print keys: the sum of the tracer and the mean age, CGS
hdr = open(os.path.join(work, "rk4", "statout.dat")).readline()
t.check("tracer" in hdr and "age[s]" in hdr and "tag" in hdr, "print keys with units: %s" % hdr.strip())

# a checkpoint halfway, then --restart: the same bytes
REMESH = ["--set", "remesh.plugin=akima", "--set", "remesh.threshold=0.03"]
# (the remesher on: its schedule is in the checkpoint too)
full, _ = case("full", REMESH)
half = os.path.join(work, "half")
code, _, err = run(BASE + REMESH + ["--set", "run.output_dir=" + half, "--set", "run.final_time=%g" % (T / 2),
                                    "--set", "output.checkpoint.every=%g" % (T / 2)])
t.check(code == 0, "half run: %s" % err[-800:])
code, _, err = run(["--restart", os.path.join(half, "checkpoint.jsck"), "--set", "run.final_time=%g" % T])
t.check(code == 0, "restart: %s" % err[-800:])
rows = [l.split() for l in open(os.path.join(full, "statout.dat")) if not l.startswith("#")]
t.check(rows and float(rows[-1][3]) > 0, "the remesher ran before and after the checkpoint (nref %s)"
        % (rows[-1][3] if rows else "?"))
for f in ("statout.dat", "traj.extxyz", "jet.pvd", "jet_000001.vtp"):
    a, b = os.path.join(full, f), os.path.join(half, f)
    t.check(os.path.exists(b) and open(a, "rb").read() == open(b, "rb").read(),
            "T/2 + restart + T/2: %s identical" % f)

# 1, 2 and 3 ranks, remesher on
mpirun = shutil.which("mpirun")
if mpirun and "MPI" in subprocess.run([JETSPIN, "--version"], capture_output=True, text=True).stdout:
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")
    blobs = {}
    for np in (1, 2, 3):
        out = os.path.join(work, "mpi%d" % np)
        p = subprocess.run([mpirun, "-np", str(np), JETSPIN] + BASE + REMESH +
                           ["--set", "run.output_dir=" + out, "--set", "run.final_time=6e-4",
                            # 6000 steps (13 remeshes): ranks on two cores
                            # pay a context switch per collective
                            "--set", "integrator.plugin=rk4", "--set", "run.timestep=1e-7"],
                           env=env, capture_output=True, text=True)
        t.check(p.returncode == 0, "%d ranks: %s" % (np, p.stderr[-800:]))
        for f in ("statout.dat", "traj.extxyz"):
            path = os.path.join(out, f)
            blobs.setdefault(f, []).append(open(path, "rb").read() if os.path.exists(path) else None)
        if np == 1:
            rows = [l.split() for l in open(os.path.join(out, "statout.dat")) if not l.startswith("#")]
            t.check(rows and float(rows[-1][3]) > 0, "the remesher ran (nref %s)" % (rows[-1][3] if rows else "?"))
    for f, b in blobs.items():
        t.check(b[0] is not None and all(x == b[0] for x in b), "%s identical on 1, 2 and 3 ranks" % f)
else:
    print("no MPI build: the rank checks are skipped")
t.finish()
