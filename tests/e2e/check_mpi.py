"""Replicated-data MPI: cases 2, 3 and 4 (short; 4 is stochastic) and a jet
of 500 beads (rows and Coulomb tiles split between ranks) give
byte-identical statistics and trajectory files on 1, 2 and 3 ranks, and
the debug check that hashes the state of every rank at every step finds
them identical."""
import os
import shutil
import subprocess
from jstest import JETSPIN, SRC, Tally, tmpdir

t = Tally()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")
mpirun = shutil.which("mpirun")
CASES = {
    "2": ["--set", "run.final_time=2e-3", "--set", "run.print_time=1e-4",
          "--set", "output.statdat.keys=t x st vx n f l curn curc vn mfn"],
    "3": ["--set", "run.final_time=1e-3", "--set", "run.print_time=5e-5",
          "--set", "output.statdat.keys=t x y z yz n vn lp angl st vx vy vz",
          "--set", "output.xyz.every=1e-4", "--set", "run.check_ranks=1"],
    "4": ["--set", "run.final_time=2e-4", "--set", "run.print_time=2.5e-5",
          "--set", "output.statdat.keys=t x y z yz n vn lp angl st vx vy vz",
          "--set", "output.xyz.every=1e-4", "--set", "output.frames.every=1e-4",
          "--set", "run.check_ranks=97"],
}
FILES = {"2": ["statout.dat"], "3": ["statout.dat", "traj.xyz"],
         "4": ["statout.dat", "traj.xyz", "frame000002.xyz"]}
# Rows are dealt in blocks of at least 128 beads (include/jetspin/comm.h),
# so the cases above (< 20 beads) never split the work. A jet of 500 beads
# (4 blocks: 2+2 rows on 2 ranks, 2+1+1 on 3) with a whipping nozzle splits
# the rows and the Coulomb tiles, whose partial sums the ranks exchange
# (host->tiles_reduce): the state must be bitwise that of one rank at every
# step (check_ranks = 1) and the files identical.
HARD3 = os.path.join(SRC, "tests", "hard", "case3-like.ini")
CASES["500"] = ["--config", HARD3, "--set", "jet.points=500", "--set", "jet.initial_length=10",
                "--set", "jet.collector_distance=50", "--set", "run.final_time=2e-7",
                "--set", "run.print_time=5e-8", "--set", "run.check_ranks=1",
                "--set", "output.statdat.keys=t x y z yz n st vx vy vz lp angl mxst",
                "--set", "output.xyz.every=1e-7", "--set", "output.xyz.maxnum=501"]
FILES["500"] = ["statout.dat", "traj.xyz"]
for case, extra in CASES.items():
    digests = {}
    for np in (1, 2, 3):
        d = tmpdir("mpi%s-%d" % (case, np))
        if case != "500":
            shutil.copy(os.path.join(SRC, "examples", "input-" + case, "input.dat"), d)
        args = extra if case == "500" else ["input.dat"] + extra
        p = subprocess.run([mpirun, "-np", str(np), JETSPIN] + args + ["--set", "run.output_dir=" + d]
                           if case == "500" else [mpirun, "-np", str(np), JETSPIN] + args,
                           cwd=d, env=env, capture_output=True, text=True)
        if case == "500" and np == 1:
            # the run must really hold 500 beads
            t.check(" 501 (nozzle included)" in p.stdout, "case 500: 500 beads: %s" % p.stdout[-400:])
        t.check(p.returncode == 0, "case %s on %d ranks: %s" % (case, np, p.stderr[-1500:]))
        for f in FILES[case]:
            path = os.path.join(d, f)
            digests.setdefault(f, []).append(open(path, "rb").read() if os.path.exists(path) else None)
    for f, blobs in digests.items():
        t.check(blobs[0] is not None and all(b == blobs[0] for b in blobs),
                "case %s: %s identical on 1, 2 and 3 ranks" % (case, f))
        print("case %s: %s %d bytes, identical on 1/2/3 ranks: %s"
              % (case, f, len(blobs[0] or b""), all(b == blobs[0] for b in blobs)))
t.finish()
