"""The C sources are clang-format clean (the repository's .clang-format,
clang-format 14 as Debian 12 ships it): every .c and .h file under core/,
include/, plugins/, testkit/, tests/, examples/ and bench/ passes
`clang-format --dry-run -Werror`. Another major version formats some
constructs differently, so the test is skipped (exit 77) unless version 14
is found (clang-format-14 or clang-format)."""
import os
import re
import shutil
import subprocess
import sys
from jstest import SRC, Tally

DIRS = ["core", "include", "plugins", "testkit", "tests", "examples", "bench"]


def find_14():
    for name in ("clang-format-14", "clang-format"):
        path = shutil.which(name)
        if not path:
            continue
        out = subprocess.run([path, "--version"], capture_output=True, text=True).stdout
        m = re.search(r"version (\d+)\.", out)
        if m and m.group(1) == "14":
            return path
    return None


cf = find_14()
if cf is None:
    print("clang-format 14 not found: skipped")
    sys.exit(77)
files = []
for d in DIRS:
    for root, dirs, names in os.walk(os.path.join(SRC, d)):
        dirs[:] = [x for x in dirs if not x.startswith(("build", "."))]
        files += [os.path.join(root, n) for n in names if n.endswith((".c", ".h"))]
t = Tally()
t.check(len(files) > 100, "%d C files found under %s" % (len(files), ", ".join(DIRS)))
bad = []
for f in files:
    p = subprocess.run([cf, "--dry-run", "-Werror", "--style=file", f], capture_output=True, text=True, cwd=SRC)
    if p.returncode != 0:
        bad.append(os.path.relpath(f, SRC))
t.check(not bad, "clang-format clean (run `%s -i FILE`): %s" % (os.path.basename(cf), " ".join(sorted(bad)) or "all"))
t.finish()
