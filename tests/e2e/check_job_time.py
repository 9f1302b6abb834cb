"""Batch time limits (issue 17): run.job_time and run.close_time.

The demo (case 3, 4 ms of jet time, statdat, xyz, extxyz) is run once
without a limit and once as a chain of batch jobs with job_time = 4 s and
close_time = 2 s: each job must stop on its own after about 2 s of wall
time (counted from the program's start) with exit status 3, a checkpoint
and a message saying how to continue; the next job continues with
--restart (the limit travels with the checkpoint), until one ends with
exit 0 (a job whose set-up alone took its time, on a loaded machine,
stops at its first step; the next job then gets twice the time, with
--set run.job_time on the restart). Every file the chain wrote is byte-identical to the uninterrupted
run's (checkpoints aside). A close_time that leaves nothing of job_time, or
a close_time without job_time, exits 2 naming the key."""
import os
import re

from jstest import SRC, Tally, run, tmpdir

t = Tally()
DEMO = os.path.join(SRC, "configs", "demo.ini")
COMMON = ["--set", "run.final_time=4e-3", "--set", "output.xyz.every=5e-4",
          "--set", "output.extxyz.every=5e-4", "--quiet"]
LIMIT, CLOSE = 4.0, 2.0


def files_of(d):
    out = {}
    for base, _, names in os.walk(d):
        for n in names:
            if not n.endswith(".jsck") and not n.endswith(".jsck.tmp"):
                p = os.path.join(base, n)
                out[os.path.relpath(p, d)] = open(p, "rb").read()
    return out


full = tmpdir("jobfull")
rc, out, err = run(["--config", DEMO, "--set", "run.output_dir=" + full] + COMMON)
t.check(rc == 0, "uninterrupted run: exit %d: %s" % (rc, err[-800:]))

chain = tmpdir("jobchain")
args = ["--config", DEMO, "--set", "run.output_dir=" + chain,
        "--set", "run.job_time=%g" % LIMIT, "--set", "run.close_time=%g" % CLOSE] + COMMON
stops, last_t, budget = 0, -1.0, LIMIT - CLOSE
for job in range(60):
    rc, out, err = run(args)
    if rc == 0:
        break
    ok = t.check(rc == 3, "job %d: exit %d, expected 3 (time up) or 0: %s" % (job, rc, err[-800:]))
    m = re.search(r"stopped after ([0-9.]+) s at t = ([0-9.eE+-]+) s .*"
                  r"jetspin --restart (\S+)", err)
    if not (ok and t.check(m is not None, "job %d: no stop message: %s" % (job, err))):
        break
    wall, tj, ck = float(m.group(1)), float(m.group(2)), m.group(3)
    t.check(wall >= budget - 0.05, "job %d: stopped after %.2f s, before the %.1f s it had" %
            (job, wall, budget))
    t.check(os.path.isfile(ck), "job %d: checkpoint %s missing" % (job, ck))
    nxt = ["--restart", ck, "--quiet"]
    if tj > last_t:
        stops += 1
        # the loop stops at the first step boundary after the limit: a
        # demo step takes well under a millisecond, so the stop comes at
        # the limit plus the machine's scheduling delays
        t.check(wall <= budget + max(1.5, 0.5 * budget),
                "job %d: stopped after %.2f s, expected %.1f s" % (job, wall, budget))
    else:
        # the set-up alone took the job's time (a loaded machine): the
        # next job gets twice as long, as a user would give it
        budget *= 2.0
        nxt += ["--set", "run.job_time=%g" % (budget + CLOSE)]
    last_t = max(last_t, tj)
    args = nxt
print("chain: %d jobs stopped by the limit, the last one finished (exit %d)" % (stops, rc))
t.check(rc == 0, "the chain did not finish in 60 jobs")
t.check(stops >= 1, "no job was stopped by the limit: the run is too short for the test")
a, b = files_of(full), files_of(chain)
t.check(sorted(a) == sorted(b), "other files: %s vs %s" % (sorted(a), sorted(b)))
differ = [f for f in a if f in b and a[f] != b[f]]
t.check(a and not differ, "files differ after the chain of jobs: %s" % differ)
print("%d of %d files byte-identical" % (len(a) - len(differ), len(a)))

for sets, want in (
        (["run.job_time=10", "run.close_time=10"], "run.close_time: 10 s leaves nothing"),
        (["run.close_time=5"], "run.close_time: 5 s given without run.job_time")):
    d = tmpdir("jobbad")
    extra = []
    for s in sets:
        extra += ["--set", s]
    rc, out, err = run(["--config", DEMO, "--set", "run.output_dir=" + d] + extra)
    t.check(rc == 2 and want in err, "%s: exit %d, expected 2 with '%s': %s" % (sets, rc, want, err))
t.finish()
