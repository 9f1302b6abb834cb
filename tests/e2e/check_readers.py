"""The files load in the readers people use, with the full chain: argument
ase (extxyz: get_velocities() gives the beads' velocities), mdanalysis
(psf + pdb: atoms = beads, bonds = beads - 1, positions at the pdb's
resolution) or openbabel (pdb: bonds = beads - 1 from the CONECT records,
not guessed). A reader that is not installed (scripts/setup-debian.sh does
not install them: python3-ase, python3-mdanalysis and openbabel are large)
makes the test exit 77, which ctest shows as skipped. The format rules the
readers need are checked without them by check_outputs.py."""
import os
import shutil
import subprocess
import sys
from jstest import SRC, run, tmpdir

reader = sys.argv[1]
SKIP = 77


def python_with(module):
    """An interpreter that imports module: this one, or Debian's (the
    packages install there)."""
    for exe in (sys.executable, "/usr/bin/python3"):
        if exe and os.path.exists(exe) and subprocess.run(
                [exe, "-c", "import " + module], capture_output=True).returncode == 0:
            return exe
    return None


if reader == "openbabel":
    exe = shutil.which("obabel")
else:
    exe = python_with({"ase": "ase.io", "mdanalysis": "MDAnalysis"}[reader])
if not exe:
    print("SKIP: %s is not installed (apt-get install %s)" %
          (reader, {"ase": "python3-ase", "mdanalysis": "python3-mdanalysis",
                    "openbabel": "openbabel"}[reader]))
    sys.exit(SKIP)

out = os.path.join(tmpdir("readers"), "out")
code, so, err = run(["--config", os.path.join(SRC, "configs", "demo.ini"),
                     "--set", "run.final_time=1e-3", "--set", "run.output_dir=" + out,
                     "--set", "output.pdb.every=5e-4", "--set", "output.extxyz.every=5e-4"])
if code != 0:
    print("FAIL: the run: %d %s" % (code, err[-500:]))
    sys.exit(1)


def pdb_atoms(path):
    with open(path) as f:
        return [[float(l[30:38]), float(l[38:46]), float(l[46:54])]
                for l in f if l.startswith("ATOM")]


frames = [os.path.join(out, "frame%06d" % k) for k in (1, 2)]
failed = 0
if reader == "ase":
    script = r"""
import sys, numpy as np, ase.io
frames = ase.io.read(sys.argv[1], index=":")
ok = len(frames) == 3
for a in frames:
    v, velo = a.get_velocities(), a.arrays["velo"]
    # momenta / masses against the written velocities: 11 digits, 1e-9
    ok = ok and np.allclose(v, velo, rtol=1e-9, atol=0) and np.abs(v[:, 0]).max() > 0.1
print(len(frames), ok)
"""
    p = subprocess.run([exe, "-W", "ignore", "-c", script, os.path.join(out, "traj.extxyz")],
                       capture_output=True, text=True)
    print("ase:", p.stdout.strip(), p.stderr[-300:])
    failed += p.stdout.split()[-1:] != ["True"]
elif reader == "mdanalysis":
    script = r"""
import sys, numpy as np, MDAnalysis as mda
u = mda.Universe(sys.argv[1] + ".psf", sys.argv[1] + ".pdb")
print(len(u.atoms), len(u.bonds), " ".join("%.3f" % v for v in u.atoms.positions.ravel()))
"""
    for base in frames:
        p = subprocess.run([exe, "-W", "ignore", "-c", script, base], capture_output=True, text=True)
        w = p.stdout.split()
        atoms = pdb_atoms(base + ".pdb")
        ok = (len(w) >= 2 and int(w[0]) == len(atoms) and int(w[1]) == len(atoms) - 1 and
              len(atoms) > 5 and
              # MDAnalysis keeps float32 positions: 1e-3 of the last digit
              all(abs(float(a) - b) < 1e-3 for a, b in zip(w[2:], sum(atoms, []))))
        print("mdanalysis %s: %s atoms, %s bonds (pdb %d atoms) %s" %
              (os.path.basename(base), w[:1], w[1:2], len(atoms), "ok" if ok else p.stderr[-300:]))
        failed += not ok
else:
    for base in frames:
        p = subprocess.run([exe, "-ipdb", base + ".pdb", "-osmi", "--append", "atoms bonds"],
                           capture_output=True, text=True)
        w = p.stdout.split()
        atoms = len(pdb_atoms(base + ".pdb"))
        ok = len(w) >= 4 and int(w[-2]) == atoms and int(w[-1]) == atoms - 1 and atoms > 5
        print("openbabel %s: %s (pdb %d atoms) %s" % (os.path.basename(base), w[-2:], atoms,
                                                      "ok" if ok else p.stderr[-300:]))
        failed += not ok
print("FAIL" if failed else "passed")
sys.exit(1 if failed else 0)
