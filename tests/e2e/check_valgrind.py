"""Cases 1 and 3, short, under valgrind (memcheck, full leak check): no
invalid access, no use of uninitialised values, no leak, in the core and in
every plugin the cases load (the modules are kept mapped so that valgrind
names their frames). A legacy input.dat (case 3 read by the adapter) and a
config error path run too.

Skipped, with a message, when valgrind is missing or the binary is built
with the sanitizers. For an MPI build, Open MPI's suppression file is used
when it exists (openmpi-valgrind.supp), else the test is skipped: Open MPI
alone makes valgrind report errors.
"""
import os
import re
import shutil
import subprocess
import sys

from jstest import JETSPIN, SRC, Tally, tmpdir

VALGRIND = os.environ.get("JS_VALGRIND") or shutil.which("valgrind")
MPI_SUPP = "/usr/share/openmpi/openmpi-valgrind.supp"


def skip(why):
    # 77: ctest's SKIP_RETURN_CODE (tests/robust.cmake), shown as skipped
    print("SKIPPED: " + why)
    sys.exit(77)


def main():
    if not VALGRIND:
        skip("valgrind not found")
    if os.environ.get("JS_SANITIZE", "").upper() in ("ON", "1", "TRUE", "YES"):
        skip("the build uses AddressSanitizer, which valgrind cannot run")
    ldd = subprocess.run(["ldd", JETSPIN], capture_output=True, text=True).stdout
    if "libasan" in ldd or "libubsan" in ldd:
        skip("the binary is linked with the sanitizers")
    ver = subprocess.run([JETSPIN, "--version"], capture_output=True, text=True).stdout
    base = [VALGRIND, "--error-exitcode=99", "--leak-check=full",
            "--show-leak-kinds=definite,indirect,possible",
            "--errors-for-leak-kinds=definite,indirect,possible", "--track-origins=yes",
            "--num-callers=30"]
    if "MPI" in ver:
        if not os.path.exists(MPI_SUPP):
            skip("%s is an MPI build and %s is missing; valgrind reports errors inside Open MPI"
                 % (JETSPIN, MPI_SUPP))
        base += ["--suppressions=" + MPI_SUPP,
                 "--suppressions=" + os.path.join(SRC, "tests", "valgrind-openmpi.supp")]
        print("MPI build: using " + MPI_SUPP)
    t = Tally()
    env = dict(os.environ, JETSPIN_NO_DLCLOSE="1")
    cases = [
        ("case1", ["--config", os.path.join(SRC, "configs", "case1.ini"),
                   "--set", "run.final_time=3e-5", "--set", "run.print_time=1e-5"], 0),
        ("case3", ["--config", os.path.join(SRC, "configs", "case3.ini"),
                   "--set", "run.final_time=1e-4", "--set", "run.print_time=2e-5",
                   "--set", "output.xyz.every=5e-5"], 0),
        ("case3-legacy", [os.path.join(SRC, "examples", "input-3", "input.dat"),
                          "--set", "run.final_time=2e-5", "--set", "run.print_time=1e-5",
                          "--set", "output.xyz.every=1e-5"], 0),
        ("config-error", ["--config", os.path.join(SRC, "configs", "case1.ini"),
                          "--set", "jet.viscosity=-1"], 2),
    ]
    for name, args, want in cases:
        out = tmpdir("vg-" + name)
        cmd = base + ["--log-file=" + os.path.join(out, "valgrind.log"), JETSPIN] + args + \
            ["--set", "run.output_dir=" + os.path.join(out, "out")]
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1800)
        with open(os.path.join(out, "valgrind.log")) as f:
            vlog = f.read()
        errors = re.search(r"ERROR SUMMARY: (\d+) errors", vlog)
        nerr = int(errors.group(1)) if errors else -1
        ok = t.check(p.returncode == want and nerr == 0,
                     "%s: exit %d (expected %d), valgrind: %s\n%s" %
                     (name, p.returncode, want, errors.group(0) if errors else "no summary",
                      vlog[-6000:] + p.stderr[-1000:]))
        leak = re.search(r"definitely lost: ([\d,]+) bytes", vlog)
        if ok:
            print("%-14s exit %d, %s%s" % (name, p.returncode, errors.group(0),
                                             ", definitely lost: %s bytes" % leak.group(1) if leak else
                                             ", all heap blocks freed"))
        shutil.rmtree(out, ignore_errors=True)
    t.finish()


main()
