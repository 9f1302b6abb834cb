"""A force plugin compiled outside the source tree (only the public headers,
a plain compiler line) is loaded with `load =` and changes the trajectory as
its physics says: a constant extra acceleration a moves the tip by a T^2/2
over a short time T. Also the rules of `load =`: paths relative to the config
file (or to the working folder for --set), one module loaded once, and
--describe with --config."""
import os
import subprocess
from jstest import BIN, SRC, Tally, read_table, run, tmpdir

t = Tally()
work = tmpdir("oot")
so = os.path.join(work, "drift_force.so")
cc = os.environ.get("JS_CC", "cc")
cmd = [cc, "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared",
       "-fvisibility=hidden", "-I", os.path.join(SRC, "include"),
       "-I", os.path.join(BIN, "include"),
       os.path.join(SRC, "tests", "oot", "drift_force.c"), "-o", so]
p = subprocess.run(cmd, capture_output=True, text=True)
t.check(p.returncode == 0, "out-of-tree build: %s" % p.stderr)

T, A = 1e-4, 1e4  # s, cm s^-2
base = ["--config", os.path.join(SRC, "configs", "case1.ini"),
        "--set", "run.final_time=%g" % T, "--set", "run.print_time=%g" % T]


def tip(extra, name):
    out = os.path.join(work, name)
    code, so_out, err = run(base + ["--set", "run.output_dir=" + out] + extra)
    t.check(code == 0, "%s run: %s" % (name, err))
    header, rows = read_table(os.path.join(out, "statout.dat"))
    return rows[-1][header.index("xs")], so_out


x0, _ = tip([], "plain")
x1, log = tip(["--set", "run.load=" + so, "--set", "force.drift.plugin=drift_force",
               "--set", "force.drift.accel=%g" % A], "drift")
L0 = 0.319  # cm, length unit of case 1
dx = (x1 - x0) * L0
expect = 0.5 * A * T * T
print("tip moved %.6e cm more with the plugin; a T^2/2 = %.6e cm" % (dx, expect))
t.check(abs(dx / expect - 1) < 1e-2, "displacement %.6e cm vs %.6e cm" % (dx, expect))
t.check("drift_force [force.drift]" in log, "the profile names the plugin")

# Where `load =` paths start: a path in a config file from that file's
# folder (whatever the working folder), one from --set from the working
# folder.
cfgdir = os.path.join(work, "cfg")
os.makedirs(cfgdir)
case = os.path.join(cfgdir, "case.ini")
with open(os.path.join(SRC, "configs", "case1.ini")) as f:
    text = f.read()
with open(case, "w") as f:
    f.write(text.replace("[run]\n", "[run]\nload = ../drift_force.so\n", 1))
drift = ["--set", "force.drift.plugin=drift_force", "--set", "force.drift.accel=%g" % A,
         "--set", "run.final_time=%g" % T, "--set", "run.print_time=%g" % T]
code, _, err = run(["--config", case, "--set", "run.output_dir=" + os.path.join(work, "rel")] + drift,
                   cwd="/")
t.check(code == 0, "load = ../drift_force.so in cfg/case.ini is found from the config's folder: %s" % err)
rel = ["--config", os.path.join(SRC, "configs", "case1.ini"), "--set", "run.load=drift_force.so",
       "--set", "run.output_dir=" + os.path.join(work, "set")] + drift
code, _, err = run(rel, cwd=work)
t.check(code == 0, "--set run.load=drift_force.so is found from the working folder: %s" % err)
code, _, err = run(rel, cwd=cfgdir)
t.check(code == 2 and "run.load" in err and "drift_force.so" in err,
        "--set run.load=drift_force.so from another folder: exit %d, %s" % (code, err.strip()))

# The same module twice (JETSPIN_PLUGIN_PATH and load =, by another path or
# a symbolic link) is loaded once.
link = os.path.join(work, "link.so")
os.symlink(so, link)
for path_env, load in ((work, so), (so, link), (link, os.path.join(cfgdir, "..", "drift_force.so"))):
    code, _, err = run(base + ["--set", "run.load=" + load,
                               "--set", "run.output_dir=" + os.path.join(work, "twice")] + drift,
                       env={"JETSPIN_PLUGIN_PATH": path_env})
    t.check(code == 0, "JETSPIN_PLUGIN_PATH=%s and load = %s: loaded once: %s" % (path_env, load, err))

# --describe with --config loads the config's modules first.
code, out, err = run(["--config", case, "--describe", "drift_force"], cwd="/")
t.check(code == 0 and "accel" in out and "drift_force" in out,
        "--config case.ini --describe drift_force: exit %d, %s%s" % (code, out, err))
code, out, err = run(["--describe", "drift_force"], cwd="/")
t.check(code == 2 and "no plugin named 'drift_force'" in err,
        "--describe without the config does not know it: exit %d, %s" % (code, err))
t.finish()
