"""Helpers shared by the end-to-end tests: paths, running jetspin, reading
its tables, and a tally that ends with the 'N passed, M failed' line."""
import atexit
import os
import shutil
import subprocess
import sys
import tempfile

SRC = os.environ.get("JS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("JS_BINARY_DIR", os.path.join(SRC, "build"))
JETSPIN = os.path.join(BIN, "jetspin")


def run(args, cwd=None, check=False, env=None):
    """Runs jetspin with args; returns (exit code, stdout, stderr)."""
    e = dict(os.environ)
    if env:
        e.update(env)
    p = subprocess.run([JETSPIN] + list(args), cwd=cwd, capture_output=True,
                       text=True, env=e)
    if check and p.returncode != 0:
        raise RuntimeError("jetspin %s failed (%d):\n%s\n%s" %
                           (" ".join(args), p.returncode, p.stdout[-2000:], p.stderr))
    return p.returncode, p.stdout, p.stderr


def read_table(path):
    """Rows of a statout.dat-style table: (header keys, list of float rows)."""
    header, rows = None, []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                # "t[s]" -> "t": callers ask for columns by key
                header = [w.split("[")[0] for w in line[1:].split()]
                continue
            if line.strip():
                rows.append([float(v) for v in line.split()])
    return header, rows


_tmpdirs = []


def _remove_tmpdirs():
    for d in _tmpdirs:
        shutil.rmtree(d, ignore_errors=True)


atexit.register(_remove_tmpdirs)


def tmpdir(prefix):
    """A fresh folder, removed when the test ends (whatever its result:
    the tests used to leave thousands of js-* folders in /tmp). With
    JS_KEEP_TMP=1 it is kept, to look at after a failure."""
    d = tempfile.mkdtemp(prefix="js-" + prefix + "-")
    if os.environ.get("JS_KEEP_TMP") != "1":
        _tmpdirs.append(d)
    return d


class Tally:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL: " + what)
        return ok

    def finish(self):
        print("%d passed, %d failed" % (self.passed, self.failed))
        sys.exit(1 if self.failed else 0)
