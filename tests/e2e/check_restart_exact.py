"""Exact restart for every plugin (issue 15): a run stopped by SIGTERM at an
arbitrary moment and continued with --restart writes the same bytes, in
every output file (checkpoints aside), as the run that was not stopped:
- case 5 shortened to 4 ms (Akima remesher every 0.5 ms, multiple-time-step
  Coulomb), with xyz, frames, pdb/psf and statdat;
- case 4 shortened (Platen, noise, air drag, lift);
- the demo with every writer on (xyz, frames, extxyz, vtk + .pvd, pdb + psf,
  statdat), stopped in a run started for twice the time and continued with
  --set run.final_time, after junk was appended to two of its files (what
  a run killed after its checkpoint leaves); and on 2 MPI ranks when MPI is
  built (compared with the serial run: a run is bitwise the same on any
  number of ranks); the demo again with dp54 (adaptive steps, events).
Restart rules: overrides that redefine the model (jet.viscosity,
jet.nozzle_radius, run.timestep, a force key) exit 2 with a message naming
the key; a new output section is accepted. A restart after
`truncate -s 4000 statout.dat`, or after a byte of it changed, exits 2 and
leaves the file as it was. A format-3 checkpoint (tests/data) is continued.
Checkpoints refused with their message: format 1,
a plugin record of a section the run does not have, a record shorter than
its plugin reads.

The signal is sent once statout.dat has grown past a given size (so that the
run is well inside its span), after a further random delay of up to 0.3 s:
where the run stops is not chosen by the test."""
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

from jstest import BIN, JETSPIN, SRC, Tally, run, tmpdir

t = Tally()
root = tmpdir("exact")
ONLY = sys.argv[1:]  # parts to run (case5 case4 demo adaptive mpi rules); all by default


def want(part):
    return not ONLY or part in ONLY

CK = "checkpoint.jsck"
MPIRUN = shutil.which("mpirun")
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")
with_mpi = False
try:
    with_mpi = "JS_WITH_MPI 1" in open(os.path.join(BIN, "include", "jetspin", "version.h")).read()
except OSError:
    pass


def files_of(d):
    """Every file below d (relative names), checkpoints left out."""
    out = set()
    for base, _, names in os.walk(d):
        for n in names:
            if n.endswith(".jsck") or n.endswith(".jsck.tmp"):
                continue
            out.add(os.path.relpath(os.path.join(base, n), d))
    return out


def same_files(a, b, label):
    fa, fb = files_of(a), files_of(b)
    t.check(fa == fb, "%s: other files: only in the full run %s, only in the restarted %s" %
            (label, sorted(fa - fb), sorted(fb - fa)))
    differ = [f for f in sorted(fa & fb)
              if open(os.path.join(a, f), "rb").read() != open(os.path.join(b, f), "rb").read()]
    t.check(not differ and fa, "%s: %d files differ: %s" % (label, len(differ), differ[:8]))
    print("%s: %d of %d files byte-identical" % (label, len(fa & fb) - len(differ), len(fa)))


def ranks_of(pid):
    """The jetspin processes mpirun started (its children)."""
    out = []
    for d in os.listdir("/proc"):
        try:
            if d.isdigit() and int(open("/proc/%s/stat" % d).read().rsplit(")", 1)[1].split()[1]) == pid \
                    and open("/proc/%s/comm" % d).read().strip() == "jetspin":
                out.append(int(d))
        except (OSError, IndexError, ValueError):
            pass
    return out


def stop_midway(cmd, out, grow_to, env=None, label="", to="run"):
    """Runs cmd, sends SIGTERM once out/statout.dat holds grow_to bytes (plus
    a random delay) to the process (to="run": jetspin, or mpirun) or to
    every rank mpirun started (to="ranks", as a batch system does); returns
    (exit status, stderr). Open MPI's mpirun forwards a SIGTERM of its own
    to the ranks but then exits 1 whatever they return (its abort code);
    its ranks still write the checkpoint and exit 3."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    stat = os.path.join(out, "statout.dat")
    deadline = time.time() + 120
    while p.poll() is None and time.time() < deadline:
        if os.path.exists(stat) and os.path.getsize(stat) >= grow_to:
            break
        time.sleep(0.005)
    time.sleep(random.uniform(0.0, 0.3))
    t.check(p.poll() is None, "%s: the run was still going when signalled (else lengthen it)" % label)
    if p.poll() is None:
        pids = ranks_of(p.pid) if to == "ranks" else [p.pid]
        t.check(len(pids) == (2 if to == "ranks" else 1), "%s: processes to signal: %s" % (label, pids))
        for pid in pids:
            os.kill(pid, signal.SIGTERM)
    so, se = p.communicate(timeout=120)
    expect = 1 if to == "mpirun" else 3
    t.check(p.returncode == expect and "checkpoint written" in se,
            "%s: SIGTERM to %s: exit %d (expected %d and a checkpoint): %s" %
            (label, to, p.returncode, expect, se[-600:]))
    return (3 if p.returncode == expect else p.returncode), se


def jetspin_cmd(args, ranks=0):
    if ranks:
        return [MPIRUN, "-np", str(ranks), JETSPIN] + args
    return [JETSPIN] + args


def exact_case(label, config, sets, grow_to, ranks=0, ref=None, longer=None, junk=(), to="run",
               serial_ref=False, keep=None):
    """Full run (unless ref is given), then stopped + restarted; compares."""
    env = MPI_ENV if ranks else None
    t_start = time.time()
    full = ref
    if full is None:
        full = os.path.join(root, label + "-full")
        p = subprocess.run(jetspin_cmd(["--config", config, "--quiet", "--set", "run.output_dir=" + full] + sets,
                                       0 if serial_ref else ranks),
                           capture_output=True, text=True)
        t.check(p.returncode == 0, "%s: full run: %s" % (label, p.stderr[-800:]))
    part = os.path.join(root, label + "-stopped")
    first = sets + (["--set", "run.final_time=%g" % longer[0]] if longer else [])
    code, _ = stop_midway(jetspin_cmd(["--config", config, "--quiet", "--set", "run.output_dir=" + part] + first,
                                      ranks), part, grow_to, env, label, to)
    if code != 3:
        return None
    if keep:  # the stopped run as it is, for the restart rules
        shutil.copytree(part, keep)
    for f in junk:  # what a run killed after its checkpoint leaves behind
        with open(os.path.join(part, f), "ab") as fh:
            fh.write(b"junk written after the checkpoint\n")
    again = ["--restart", os.path.join(part, CK), "--quiet"]
    if longer:
        again += ["--set", "run.final_time=%g" % longer[1]]
    p = subprocess.run(jetspin_cmd(again, ranks), capture_output=True, text=True, env=env)
    t.check(p.returncode == 0, "%s: restart: %s" % (label, p.stderr[-800:]))
    same_files(full, part, label)
    print("%s: %.1f s" % (label, time.time() - t_start))
    return full


# ---- case 5, 4 ms: Akima every 0.5 ms + coulomb_mts -------------------------
case5 = os.path.join(SRC, "configs", "case5.ini")
text5 = open(case5).read()
t.check("plugin = coulomb_mts" in text5, "case 5 uses coulomb_mts")
# threshold and spacing 0.2 cm, steps of 2e-8 s: remeshes at 2.2, 2.6, 3.2
# and 3.6 ms with 80 beads at the end (a few seconds per run); the signal
# comes at about
# 2.4 ms (statout.dat of 10400 bytes), while the remesher waits out its
# `every` and coulomb_mts is inside a cycle of its lists
S5 = ["--set", "run.final_time=0.004", "--set", "remesh.every=5e-4",
      "--set", "remesh.threshold=0.2", "--set", "remesh.spacing=0.2",
      "--set", "run.timestep=2e-8",
      "--set", "run.print_time=5e-5",
      "--set", "output.xyz.every=5e-4", "--set", "output.frames.every=5e-4",
      "--set", "output.pdb.every=2.5e-4"]
if want("case5"):
    exact_case("case5", case5, S5, 10400)

# ---- case 4, shortened: Platen, noise, air drag, lift -------------------------
case4 = os.path.join(SRC, "configs", "case4.ini")
S4 = ["--set", "run.final_time=1.5e-3", "--set", "run.print_time=1e-5",
      "--set", "output.statdat.keys=t x y z yz n vn lp st vx vy vz",
      "--set", "output.xyz.every=1e-4", "--set", "output.frames.every=1e-4"]
if want("case4"):
    exact_case("case4", case4, S4, 8000)

if ONLY and not any(w in ONLY for w in ("demo", "adaptive", "mpi", "rules")):
    t.finish()
# ---- the demo with every writer -------------------------------------------------
demo = os.path.join(root, "demo.ini")
writers = """
[output.extxyz]
every = 2e-4
[output.frames]
every = 2e-4
[output.vtk]
every = 2e-4
[output.pdb]
every = 2e-4
rescale = 10
"""
text = open(os.path.join(SRC, "configs", "demo.ini")).read().split("[output.extxyz]")[0]
open(demo, "w").write(text + writers)
SD = ["--set", "integrator.plugin=heun", "--set", "run.final_time=3e-3", "--set", "run.print_time=2e-5", "--set", "output.xyz.every=2e-4"]
if want("demo"):
    ref = exact_case("demo", demo, SD, 9000, longer=(6e-3, 3e-3), junk=("statout.dat", "traj.extxyz"),
                     keep=os.path.join(root, "rules") if want("rules") else None)
    need = ("traj.xyz", "traj.extxyz", "jet.pvd", "jet_000003.vtp", "frame000003.xyz", "frame000003.pdb",
            "frame000003.psf", "statout.dat")
    missing = [f for f in need if not os.path.exists(os.path.join(ref, f))]
    t.check(not missing, "demo: writers' files missing: %s" % missing)
if want("adaptive"):
    # dp54 with event location: the controller's memory is plugin state
    SA = ["--set", "integrator.plugin=dp54", "--set", "integrator.rtol=1e-10", "--set", "integrator.atol=1e-13",
          "--set", "run.final_time=1e-2", "--set", "run.print_time=5e-5", "--set", "output.xyz.every=5e-4",
          "--set", "output.extxyz.every=5e-4", "--set", "output.frames.every=5e-4",
          "--set", "output.vtk.every=5e-4", "--set", "output.pdb.every=5e-4"]
    exact_case("demo-dp54", demo, SA, 25000)
    # gsl_odeiv2 (rkf45): GSL's driver is reset at the restart (the step it
    # proposed comes back through the core's saved proposal as well); at
    # dp54's tolerances, which keep it running ~2 s (at its default 1e-6 it
    # ended in 0.4 s, before the signal)
    SG = ["--set", "integrator.plugin=gsl_odeiv2"] + SA[2:]
    exact_case("demo-gsl", demo, SG, 25000)
if not want("mpi"):
    pass
elif with_mpi and MPIRUN:
    # shorter runs: ranks that wait for each other at every evaluation are
    # slow on a shared machine; each against a serial run of its own.
    # 1.6e-3 s: with the faster AVX2 kernel the run to 8e-4 s wrote its last
    # 3 kB in less than the random delay, and ended before the signal
    exact_case("demo-2ranks", demo, SD + ["--set", "run.final_time=1.6e-3"], 6000, ranks=2,
               to="ranks", serial_ref=True)
    # 2e-3 s: the run must outlast the wait for 5000 bytes of statistics
    # plus the random delay on an idle machine too (at 3e-4 s it ended
    # before the signal)
    exact_case("case4-2ranks", case4, S4 + ["--set", "run.final_time=2e-3"], 5000, ranks=2,
               to="mpirun", serial_ref=True)
else:
    print("MPI not built: the 2-rank restart is not tested")

# ---- restart rules ----------------------------------------------------------------
if not want("rules"):
    t.finish()
rules = os.path.join(root, "rules")
if not os.path.isdir(rules):  # the demo's stopped run, or one of its own
    stop_midway([JETSPIN, "--config", demo, "--quiet", "--set", "run.output_dir=" + rules] + SD,
                rules, 9000, label="rules")
ck = os.path.join(rules, CK)  # its run.output_dir is the folder it was written in: name this one
before = {f: open(os.path.join(rules, f), "rb").read() for f in files_of(rules)}
for kv in ("jet.viscosity=30", "jet.nozzle_radius=0.006", "run.timestep=2e-8",
           "force.surface_tension.tension=30", "integrator.plugin=rk4", "run.seed=5"):
    code, out, err = run(["--restart", ck, "--set", kv])
    key = kv.split("=")[0]
    t.check(code == 2 and key in err and "cannot change on --restart" in err,
            "--restart --set %s: exit %d, %r" % (kv, code, err[-400:]))
after = {f: open(os.path.join(rules, f), "rb").read() for f in files_of(rules)}
t.check(before == after, "refused overrides left the files as they were")

stat = os.path.join(rules, "statout.dat")
size = os.path.getsize(stat)
t.check(size > 4000, "statout.dat holds %d bytes at the checkpoint, more than 4000" % size)
keep = open(stat, "rb").read()
subprocess.run(["truncate", "-s", "4000", stat], check=True)
cut = open(stat, "rb").read()
code, out, err = run(["--restart", ck, "--set", "run.output_dir=" + rules])
t.check(code == 2 and "statout.dat" in err and str(size) in err,
        "restart after truncate -s 4000: exit %d, %r" % (code, err[-500:]))
t.check(open(stat, "rb").read() == cut, "the truncated statout.dat is unchanged by the refused restart")
changed = bytearray(keep)
changed[len(changed) // 2] ^= 0x01
open(stat, "wb").write(bytes(changed))
code, out, err = run(["--restart", ck, "--set", "run.output_dir=" + rules])
t.check(code == 2 and "statout.dat" in err and "changed" in err,
        "restart after a changed byte: exit %d, %r" % (code, err[-500:]))
t.check(open(stat, "rb").read() == bytes(changed), "the changed statout.dat is unchanged by the refused restart")
os.remove(stat)
code, out, err = run(["--restart", ck, "--set", "run.output_dir=" + rules])
t.check(code == 2 and "statout.dat" in err, "restart without statout.dat: exit %d, %r" % (code, err[-500:]))
open(stat, "wb").write(keep)

# a checkpoint of format 1 (before plugin state), checksum made right
def fnv1a(data):
    h = 1469598103934665603
    for c in data:
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


# the format this build writes, from its source (core/checkpoint.h)
CKPT = int(re.search(r"#define JS_CKPT_VERSION (\d+)u",
                     open(os.path.join(SRC, "core", "checkpoint.h")).read()).group(1))
raw = bytearray(open(ck, "rb").read())
t.check(int.from_bytes(raw[8:16], "little") == CKPT, "the checkpoint is of format %d" % CKPT)
raw[8:16] = (1).to_bytes(8, "little")
body = bytes(raw[:-8])
old_ck = os.path.join(root, "format1.jsck")
open(old_ck, "wb").write(body + fnv1a(body).to_bytes(8, "little"))
code, out, err = run(["--restart", old_ck])
t.check(code == 2 and "format 1" in err and "older jetspin" in err,
        "a format-1 checkpoint refused: %d %r" % (code, err[-300:]))

# a checkpoint of format 3 (written by jetspin 775f3e6, before format 4 added
# the event prediction's history) is continued: the prediction starts
# afresh, so the rows after it are close to a run of this build, not equal
f3 = os.path.join(root, "format3")
shutil.copytree(os.path.join(SRC, "tests", "data", "checkpoint-format3"), f3)
before = open(os.path.join(f3, "statout.dat"), "rb").read()
code, out, err = run(["--restart", os.path.join(f3, "checkpoint.jsck"), "--quiet",
                      "--set", "run.output_dir=" + f3, "--set", "run.final_time=3e-3"])
after = open(os.path.join(f3, "statout.dat"), "rb").read()
t.check(code == 0 and after.startswith(before) and len(after) > len(before),
        "a format-3 checkpoint continued: exit %d, statout.dat %d -> %d bytes %r" %
        (code, len(before), len(after), err[-300:]))
fresh3 = os.path.join(root, "format3-fresh")
cfg3 = os.path.join(root, "format3.ini")
demo_text = open(os.path.join(SRC, "configs", "demo.ini")).read()
open(cfg3, "w").write(demo_text[:demo_text.index("[output.log]")] +
                      "[output.statdat]\nkeys = t x yz n vn angl lp\n")
run(["--config", cfg3, "--quiet", "--set", "run.output_dir=" + fresh3,
     "--set", "run.final_time=3e-3"], check=True)
last = [float(v) for v in after.decode().strip().splitlines()[-1].split()]
ref3 = [float(v) for v in open(os.path.join(fresh3, "statout.dat")).read().strip().splitlines()[-1].split()]
worst3 = max(abs(a - b) / abs(b) for a, b in zip(last[1:], ref3[1:]) if b)
print("format 3: at t = %.10g s the worst relative difference from this build's run is %.2e" % (last[1], worst3))
# measured 2026-12-21: 9.1e-6 (dp54 rtol 1e-6; the two runs' steps differ)
t.check(abs(last[1] - 3e-3) < 1e-12 and worst3 < 3e-5,
        "format 3: t = %.10g s, worst relative difference from this build's run %.2e" % (last[1], worst3))

# plugin records that do not fit: a section the run does not have, a record
# shorter than its plugin reads (the vtk output's: frame count, then times)
def u64(v):
    return v.to_bytes(8, "little")


def write_fixed(path, data):
    open(path, "wb").write(data + u64(fnv1a(data)))


good = open(ck, "rb").read()[:-8]
key = u64(10) + b"output.vtk" + u64(3) + b"vtk"
at = good.find(key)
t.check(at > 0 and good.count(key) == 1, "the vtk record found in the checkpoint")
if at > 0:
    bad = os.path.join(root, "records.jsck")
    write_fixed(bad, good.replace(key, u64(10) + b"output.vtX" + u64(3) + b"vtk"))
    code, out, err = run(["--restart", bad, "--set", "run.output_dir=" + rules])
    t.check(code == 2 and "[output.vtX]" in err and "does not have" in err,
            "a record of an unknown section refused: %d %r" % (code, err[-300:]))
    lpos = at + len(key)
    length = int.from_bytes(good[lpos:lpos + 8], "little")
    t.check(length >= 16, "the vtk record holds its frames (%d bytes)" % length)
    short = good[:lpos] + u64(length - 8) + good[lpos + 8:lpos + 8 + length - 8] + good[lpos + 8 + length:]
    write_fixed(bad, short)
    code, out, err = run(["--restart", bad, "--set", "run.output_dir=" + rules])
    t.check(code == 2 and "[output.vtk]" in err and "passes its end" in err,
            "a short record refused: %d %r" % (code, err[-300:]))

# allowed: the final time, output keys, a new output, another folder holding the files
moved = os.path.join(root, "moved")
shutil.copytree(rules, moved)
code, out, err = run(["--restart", ck, "--set", "run.output_dir=" + moved, "--set", "run.final_time=2e-3",
                      "--set", "output.statdat.keys=t x yz n vn angl lp curn",
                      "--set", "output.more.plugin=extxyz", "--set", "output.more.file=more.extxyz",
                      "--set", "output.more.every=4e-4"])
t.check(code == 0, "restart with allowed overrides: %d %r" % (code, err[-500:]))
t.check(os.path.exists(os.path.join(moved, "more.extxyz")), "the output added on --restart wrote its file")
t.check(open(stat, "rb").read() == keep, "a restart into another folder left the first one alone")
code, out, err = run(["--restart", ck, "--set", "run.output_dir=" + os.path.join(root, "empty")])
t.check(code == 2 and "statout.dat" in err, "restart into a folder without the files: %d %r" % (code, err[-300:]))
t.finish()
