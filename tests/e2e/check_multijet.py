"""Several jets (issue 20, docs/model.md "Several jets").

1. Symmetry: two jets of case 3 from needles at y = -0.5 and +0.5 cm with
   rotating nozzles half a turn apart (tests/data/multijet-pair.ini) are
   images of each other under the half turn about the x axis, (x, y, z) ->
   (x, -y, -z), to 5e-13 relative at 0.5, 1 and 1.5 ms (achieved: 0 at
   every frame with the jet-symmetric Coulomb order, at the frames'
   resolution of 1e-13 cm; 6.0e-14 at 1.5 ms with jet_sum = merged). The
   phases 0.3 and 0.3 + pi are not a half turn bit for bit (cos(x + pi) is
   not -cos(x) in floating point), so later the difference grows; exact
   images are declared with [nozzle_array] mirror (check_multijet_mirror.py).
2. Ranks: two jets of 250 beads (rows and Coulomb tiles split between
   ranks) give byte-identical statistics and trajectories on 1, 2 and 3
   MPI ranks, with the state hashed at every step (run.check_ranks = 1).
   A serial build started by mpirun on 2 ranks refuses to run (exit 2):
   the copies would write the same files.
3. Repulsion: of three jets 1 cm apart (configs/multijet-line3.ini) the
   outer tips stand further out at 1 ms than the single jet's tip moved by
   their needle's offset by more than 5e-3 cm (achieved: 0.0145 and 0.0139
   cm further out), the middle one within 1e-3 cm of the single jet's
   (achieved 5.1e-4 cm).
4. dp54 (adaptive steps, each chain's events located) agrees with Heun.
5. Checkpoints: a restarted run of three jets writes the same bytes as the
   run without restart (Heun and dp54).
"""
import glob
import os
import re
import shutil
import subprocess
from jstest import JETSPIN, SRC, Tally, run, tmpdir

t = Tally()


def frames(d):
    out = []
    for fn in sorted(glob.glob(os.path.join(d, "frame*.xyz"))):
        lines = open(fn).read().split("\n")
        n = int(lines[0])
        out.append([[float(v) for v in re.findall(r"-?\d+\.\d{5}", l)] for l in lines[2:2 + n]])
    return out


# 1. the half-turn symmetry of a pair
PAIR = os.path.join(SRC, "tests", "data", "multijet-pair.ini")
d = tmpdir("mj-pair")
code, out, err = run(["--config", PAIR, "--set", "run.final_time=1.5e-3", "--set", "run.output_dir=" + d,
                      "--quiet"])
t.check(code == 0, "the pair runs: %s" % err[-800:])
fr = frames(d)
t.check(len(fr) == 3, "3 frames (t = 0.5, 1, 1.5 ms): %d" % len(fr))
for k, P in enumerate(fr):
    h = len(P) // 2
    t.check(len(P) % 2 == 0 and h > 1, "frame %d: two chains of equal length (%d beads)" % (k, len(P)))
    A, B = P[:h], P[h:]
    big = max(abs(c) for p in P for c in p)
    e = max(max(abs(a[0] - b[0]), abs(a[1] + b[1]), abs(a[2] + b[2])) for a, b in zip(A, B)) / big
    print("t = %.1f ms: %d beads a jet, half-turn asymmetry %.2e relative" % (0.5 * (k + 1), h, e))
    t.check(e <= 5e-13, "frame %d: the jets are half-turn images to 5e-13 (%.2e)" % (k + 1, e))
    # and not trivially: the jets have left their needles' line
    if k == len(fr) - 1:
        t.check(max(abs(a[2]) for a in A) > 1e-3 * 1e8, "the jets whip out of the plane z = 0")

# 2. 1, 2 and 3 ranks
mpirun = shutil.which("mpirun")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")
HARD3 = os.path.join(SRC, "tests", "hard", "case3-like.ini")
ARGS = ["--config", HARD3, "--set", "jet.points=250", "--set", "jet.initial_length=5",
        "--set", "jet.collector_distance=50", "--set", "run.final_time=2e-7",
        "--set", "run.print_time=5e-8", "--set", "run.check_ranks=1",
        "--set", "output.statdat.keys=t x y z yz n st vx vy vz",
        "--set", "output.xyz.every=1e-7", "--set", "output.xyz.maxnum=600",
        "--set", "output.frames.every=1e-7", "--set", "output.frames.rescale=1e8",
        "--set", "nozzle_array.layout=line", "--set", "nozzle_array.count=2",
        "--set", "nozzle_array.spacing=1"]
with_mpi = "MPI" in subprocess.run([JETSPIN, "--version"], capture_output=True, text=True).stdout
if mpirun and with_mpi:
    blobs = {}
    for np in (1, 2, 3):
        d = tmpdir("mj-mpi%d" % np)
        p = subprocess.run([mpirun, "-np", str(np), JETSPIN] + ARGS + ["--set", "run.output_dir=" + d],
                           env=env, capture_output=True, text=True)
        t.check(p.returncode == 0, "two jets on %d ranks: %s" % (np, p.stderr[-1500:]))
        for f in ("statout.dat", "traj.xyz", "frame000002.xyz"):
            path = os.path.join(d, f)
            blobs.setdefault(f, []).append(open(path, "rb").read() if os.path.exists(path) else None)
    n = frames(d)
    t.check(len(n[-1]) == 502, "two chains of 251 beads: %d" % len(n[-1]))
    for f, b in blobs.items():
        t.check(b[0] is not None and all(x == b[0] for x in b), "%s identical on 1, 2 and 3 ranks" % f)
elif mpirun:
    d = tmpdir("mj-serial")
    p = subprocess.run([mpirun, "-np", "2", JETSPIN] + ARGS + ["--set", "run.output_dir=" + d],
                       env=env, capture_output=True, text=True)
    t.check(p.returncode != 0 and "built without MPI" in p.stderr and not os.listdir(d),
            "a serial jetspin on 2 ranks refuses and writes nothing: %d %s" % (p.returncode, p.stderr[-300:]))
    p = subprocess.run([JETSPIN] + ARGS + ["--set", "run.output_dir=" + d],
                       env=dict(env, OMPI_COMM_WORLD_SIZE="2"), capture_output=True, text=True)
    t.check(p.returncode == 2, "serial build, OMPI_COMM_WORLD_SIZE=2: exit %d" % p.returncode)
else:
    print("mpirun not found: the ranks check is skipped")

# 3. three jets repel
LINE3 = os.path.join(SRC, "configs", "multijet-line3.ini")
CASE3 = os.path.join(SRC, "configs", "case3.ini")
tips = {}
for name, cfg in (("line3", LINE3), ("single", CASE3)):
    d = tmpdir("mj-" + name)
    code, out, err = run(["--config", cfg, "--set", "run.final_time=1e-3", "--set", "run.print_time=1e-4",
                          "--set", "output.xyz.every=1e-3", "--set", "output.frames.every=1e-3",
                          "--set", "output.frames.rescale=1e8", "--set", "run.output_dir=" + d, "--quiet"])
    t.check(code == 0, "%s runs: %s" % (name, err[-800:]))
    P = frames(d)[-1]
    tips[name] = P
single = tips["single"][0][1] / 1e8
P = tips["line3"]
# the chains one after the other, each ending at its nozzle (x = 0)
starts = [0] + [i + 1 for i, p in enumerate(P[:-1]) if p[0] == 0.0]
t.check(len(starts) == 3, "three chains: %d" % len(starts))
if len(starts) == 3:
    y = [P[s][1] / 1e8 for s in starts]
    print("tip y at 1 ms: jets %s cm, single jet %.5f cm" % (" ".join("%.5f" % v for v in y), single))
    t.check(y[0] < single - 1.0 - 5e-3, "jet 1 bent outward (%.5f < %.5f)" % (y[0], single - 1.005))
    t.check(y[2] > single + 1.0 + 5e-3, "jet 3 bent outward (%.5f > %.5f)" % (y[2], single + 1.005))
    t.check(abs(y[1] - single) < 1e-3, "the middle jet as the single one (%.2e)" % abs(y[1] - single))

# 4. an adaptive integrator: dp54 (its default tolerances) with the three jets, each chain's
# insertion located by the step as for one jet, agrees with the Heun run above (1e-8 s steps)
# at 1 ms: the same beads, positions within 5e-4 cm (achieved 6.3e-5 cm, about Heun's own
# error at that step)
d = tmpdir("mj-dp54")
code, out, err = run(["--config", LINE3, "--set", "integrator.plugin=dp54", "--set", "run.final_time=1e-3",
                      "--set", "run.print_time=1e-4", "--set", "output.xyz.every=1e-3",
                      "--set", "output.frames.every=1e-3", "--set", "output.frames.rescale=1e8",
                      "--set", "run.output_dir=" + d, "--quiet"])
t.check(code == 0, "line3 with dp54 runs: %s" % err[-800:])
if code == 0:
    A = frames(d)[-1]
    t.check(len(A) == len(P), "dp54 and heun: the same beads (%d, %d)" % (len(A), len(P)))
    if len(A) == len(P):
        e = max(abs(a - b) for p, q in zip(A, P) for a, b in zip(p, q)) / 1e8
        print("dp54 against heun at 1 ms: max position difference %.2e cm" % e)
        t.check(e < 5e-4, "dp54 agrees with heun to 5e-4 cm (%.2e)" % e)

# 5. checkpoints of several jets: three jets to 0.6 ms, and to 0.3 ms + restart from its
# checkpoint + 0.3 ms, write the same bytes (fixed steps and dp54's adaptive ones)
for integ in ("heun", "dp54"):
    base = ["--config", LINE3, "--set", "integrator.plugin=" + integ, "--set", "run.print_time=1e-4",
            "--set", "output.xyz.every=2e-4", "--set", "output.checkpoint.every=1.5e-4", "--quiet",
            # interval means and counters per jet (KEY.J) as well as over all jets: the
            # checkpoint carries both sets of sums
            "--set", "output.statdat.keys=t x n vn lp curn mins x.2 n.2 vn.2 lp.2 vn.3 curn.3 mins.3"]
    full, half = tmpdir("mj-ck-full-" + integ), tmpdir("mj-ck-half-" + integ)
    c1, _, e1 = run(base + ["--set", "run.final_time=6e-4", "--set", "run.output_dir=" + full])
    c2, _, e2 = run(base + ["--set", "run.final_time=3e-4", "--set", "run.output_dir=" + half])
    c3, _, e3 = run(["--restart", os.path.join(half, "checkpoint.jsck"), "--set", "run.final_time=6e-4",
                     "--quiet"])
    t.check(c1 == 0 and c2 == 0 and c3 == 0, "%s: runs and restart: %s" % (integ, (e1 + e2 + e3)[-800:]))
    for f in ("statout.dat", "traj.xyz"):
        a, b = os.path.join(full, f), os.path.join(half, f)
        ok = os.path.exists(a) and os.path.exists(b) and open(a, "rb").read() == open(b, "rb").read()
        t.check(ok, "%s: %s of the restarted run identical to the run without restart" % (integ, f))
t.finish()
