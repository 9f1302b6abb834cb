"""SIGINT and SIGTERM during the set-up: case 1 with two slow forces
(tests/plugins/slow_setup.c, 3 s each in create()). The signal is sent once
the first one has started (it writes a marker file), so the test does not
depend on timing. The run must stop after that create() with exit status 3
and the set-up message, before the second slow force starts, and leave
nothing behind: no checkpoint, no output folder. (Before, the set-up went
on to the end and the loop wrote a checkpoint of step 0.)"""
import os
import shutil
import signal
import subprocess
import time

from jstest import BIN, JETSPIN, SRC, Tally, tmpdir

t = Tally()
so = os.path.join(BIN, "tests", "testplugins", "slow_setup.so")
if not t.check(os.path.isfile(so), "test plugin %s not built" % so):
    t.finish()
for sig in (signal.SIGINT, signal.SIGTERM):
    tmp = tmpdir("signal")
    try:
        out = os.path.join(tmp, "out")
        m1, m2 = os.path.join(tmp, "m1"), os.path.join(tmp, "m2")
        args = [JETSPIN, "--config", os.path.join(SRC, "configs", "case1.ini"),
                "--set", "run.load=" + so,
                "--set", "run.output_dir=" + out]
        for name, m in (("slow1", m1), ("slow2", m2)):
            args += ["--set", "force.%s.plugin=slow_setup" % name,
                     "--set", "force.%s.seconds=3" % name,
                     "--set", "force.%s.marker=%s" % (name, m)]
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 60
        while not os.path.exists(m1) and p.poll() is None and time.time() < deadline:
            time.sleep(0.02)
        started = os.path.exists(m1)
        t.check(started, "%s: the first slow force never started" % sig.name)
        if started:
            p.send_signal(sig)
        try:
            so_text, se = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            so_text, se = p.communicate()
            t.check(False, "%s: no end 60 s after the signal" % sig.name)
            continue
        t.check(p.returncode == 3, "%s: exit status %d, expected 3: %s" %
                (sig.name, p.returncode, se.strip()[-400:]))
        t.check("during the set-up" in se and "jetspin: error: " in se,
                "%s: message %r" % (sig.name, se.strip()[-400:]))
        t.check(not os.path.exists(m2), "%s: the set-up went on to the second slow force" % sig.name)
        left = os.listdir(out) if os.path.isdir(out) else []
        t.check(not left, "%s: files left in the output folder: %s" % (sig.name, left))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
t.finish()
