"""The terminal: the progress line on a TTY (one line, redrawn, cleared
before every log row, absent when stderr is not a terminal), --quiet
(errors and warnings only) and the usage without arguments."""
import os
import pty
import re
import subprocess
from jstest import JETSPIN, SRC, Tally, run, tmpdir

t = Tally()
case = ["--config", os.path.join(SRC, "configs", "demo.ini"),
        "--set", "run.final_time=2e-3"]


def run_on_tty(args):
    """Runs jetspin with stdout and stderr on one pseudo-terminal, as a
    user's terminal sees them; returns (exit code, raw bytes as text)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([JETSPIN] + args, stdout=slave, stderr=slave,
                         stdin=subprocess.DEVNULL)
    os.close(slave)
    chunks = []
    while True:
        try:
            b = os.read(master, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not b:
            break
        chunks.append(b)
    os.close(master)
    return p.wait(), b"".join(chunks).decode("utf-8", "replace")


out = tmpdir("tty")
code, raw = run_on_tty(case + ["--set", "run.output_dir=" + os.path.join(out, "a")])
t.check(code == 0, "tty run: exit %d" % code)
t.check("ETA" in raw and "\r\033[K" in raw, "a progress line is drawn on a TTY")
# What the terminal shows: every newline-ended line keeps only what follows
# its last carriage return; no shown line may carry the progress text.
# (the terminal turns "\n" into "\r\n")
shown = [ln.rstrip("\r").split("\r")[-1].replace("\033[K", "")
         for ln in raw.split("\n")]
glued = [ln for ln in shown if "ETA" in ln]
t.check(not glued, "a log row glued to the progress line: %r" % glued[:2])
rows = [ln for ln in shown if re.match(r"\s+\d+\s+0\.\d+\s", ln)]
t.check(len(rows) == 20, "20 log rows, each on its own line: %d" % len(rows))
# the last line before the summary is clear (no progress left behind)
before = [ln for ln in shown[:shown.index("Run summary")] if ln.strip()]
t.check("ETA" not in before[-1], "the progress line is cleared before the summary")
# not a TTY: no progress line at all
code, so, err = run(case + ["--set", "run.output_dir=" + os.path.join(out, "b")])
t.check(code == 0 and "ETA" not in so + err and "\033" not in so + err,
        "no progress and no escape codes when not a TTY: %r" % err[-200:])
# --quiet: no log table, no header, no summary; warnings on stderr
code, so, err = run(case + ["--quiet", "--set", "run.print_time=1.00005e-4",
                            "--set", "run.output_dir=" + os.path.join(out, "c")])
t.check(code == 0 and so == "", "--quiet writes nothing on stdout: %r" % so[:200])
t.check("warning: run.print_time" in err and "Run summary" not in err,
        "--quiet keeps the warnings (on stderr): %r" % err)
code, raw = run_on_tty(case + ["--quiet", "--set", "run.output_dir=" + os.path.join(out, "d")])
t.check(code == 0 and "ETA" not in raw and "jetspin 0" not in raw,
        "--quiet on a TTY: no progress, no header: %r" % raw[:200])
# no arguments: the usage, exit 2, no "error: failed"
code, so, err = run([])
t.check(code == 2 and err.startswith("usage: jetspin") and "error:" not in err,
        "no arguments: usage and exit 2: %d %r" % (code, err))
t.finish()
