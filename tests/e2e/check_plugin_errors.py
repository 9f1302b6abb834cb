"""The loader's error classes: another ABI major, a module without the entry
point, a missing symbol, two plugins with one name, an incomplete ops table;
and a plugin calling a host function its kind may not call.
Each is a clear message and exit status 2 when the config loads it; a broken
module found on JETSPIN_PLUGIN_PATH does not stop a run that does not need
it, and is listed with its reason."""
import os
from jstest import BIN, SRC, Tally, run

# this build's plugin ABI, "major.minor", from its generated version.h
_ver = open(os.path.join(BIN, "include", "jetspin", "version.h")).read()
ABI = "%s.%s" % tuple(l.split()[2] for l in _ver.splitlines()
                      if l.startswith(("#define JS_ABI_MAJOR", "#define JS_ABI_MINOR")))

BAD = os.path.join(BIN, "tests", "badplugins")
CASE = os.path.join(SRC, "configs", "case1.ini")
SHORT = ["--set", "run.final_time=1e-6", "--set", "run.print_time=1e-6"]
t = Tally()


def load(mod, pattern):
    code, so, err = run(["--config", CASE, "--set", "run.load=" + os.path.join(BAD, mod)] + SHORT)
    t.check(code == 2, "%s: exit %d, expected 2: %s" % (mod, code, err.strip()))
    t.check(pattern in err, "%s: %r not in %r" % (mod, pattern, err.strip()))


load("tp_bad_abi.so", "was built for plugin ABI 99.0, this jetspin has ABI %s" % ABI)
load("tp_abi1.so", "plugin 'old_force' was built for plugin ABI 1.1, this jetspin has ABI %s: " % ABI +
     "rebuild the module against this jetspin's headers")
load("tp_no_entry.so", "no 'jetspin_plugin_init' entry point")
load("tp_missing_symbol.so", "undefined symbol: js_symbol_that_does_not_exist")
load("tp_dup_name.so", "plugin name 'heun' is already registered")
load("tp_bad_ops.so", "lacks a mandatory operation")

env = {"JETSPIN_PLUGIN_PATH": BAD}
code, so, err = run(["--config", CASE] + SHORT, env=env, cwd=BIN)
t.check(code == 0, "a run that needs none of the broken modules still runs: %s" % err)
code, so, err = run(["--list-plugins"], env=env)
t.check(code == 0 and "not loaded:" in so and "tp_bad_abi.so" in so, "--list-plugins names the modules that failed")
code, so, err = run(["--config", CASE, "--set", "force.x.plugin=future_force"] + SHORT, env=env)
t.check(code == 2 and "no force plugin named 'future_force'" in err and "not loaded:" in err
        and "ABI 99.0" in err, "asking for a plugin whose module failed says why: %r" % err)

# The host table of a kind refuses what that kind may not call: a force
# inserting a bead, opening a file, or noting a release (a function without
# a status: the run stops at the core's next check), from create or accel.
MIS = os.path.join(BAD, "tp_forbidden.so")
for call in ("jet_insert", "open_output", "note_release"):
    for when in ("create", "accel"):
        code, so, err = run(["--config", CASE, "--set", "run.load=" + MIS,
                             "--set", "force.x.plugin=misbehave",
                             "--set", "force.x.call=" + call,
                             "--set", "force.x.when=" + when] + SHORT)
        want = "[force.x] misbehave: %s is not available to force plugins" % call
        t.check(code == 2 and want in err,
                "forbidden %s from %s: exit %d, %r" % (call, when, code, err.strip()))
        t.check("Traceback" not in err and "Segmentation" not in err, "no crash")
t.finish()
