"""Outputs and print keys of several jets (issue 20, docs/output.md
"Several jets", ABI 2.3 js_jet.njets/first/chains and js_landing_log.jet).

1. Two jets that do not interact (tests/data/multijet-free.ini: case 3
   without Coulomb, needles at y = 0 and 3 cm, same phase) against the
   single jet of the same file without [nozzle_array]:
   - the keys of jet 1 (KEY.1) are the single jet's KEY, bit for bit as
     printed (achieved: every one of 20 keys identical on every row);
   - jet 2 is jet 1 moved by 3 cm along y: yz.2, angl.2 (measured from its
     own needle), x.2, n.2 ... agree with jet 1's to 1e-9 relative
     (achieved 4.5e-12 for yz; the 3 cm shift rounds the positions);
   - the all-jets keys: n, f, curn, mcol, nland the sums, vn and lp the
     means, x the farthest tip, mxst the largest;
   - extxyz: the last column jet:I:1, the rows of jet 1 are the single
     jet's rows; VTK: point data jet and one polyline per jet; PDB/PSF: one
     chain ID and one segment per jet, no bond across; deposit: a jet
     column whose rows of jet 1 are the single jet's rows and whose counts
     per jet are nland.1 and nland.2;
   - a run of one jet accepts KEY.1 (= KEY) and writes no jet column.
2. Three interacting jets (configs/multijet-line3.ini, 1.5 ms): the
   all-jets keys are consistent with the per-jet ones (n, curn sums, x the
   largest x.J and y, yz of that jet, vn the mean), and x.J, y.J, z.J are
   the leading bead of jet J in the extxyz frame of the same instant.
3. Bad keys exit 2 with file:line: a jet past the last (x.4 of 3), a key
   without per-jet value (nms.2), jet 0, a key that does not exist.
"""
import os
import re
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
FREE = os.path.join(SRC, "tests", "data", "multijet-free.ini")
KEYS = "t x y z yz angl n f l vn vc svc rc lp curn curc mfc mjet mins mcol mxst mxsx nland".split()


def keys_for(K):
    out = list(KEYS)
    for k in KEYS[1:]:
        out += ["%s.%d" % (k, j) for j in range(1, K + 1)]
    return " ".join(out)


def columns(path):
    """statout.dat as {key: [printed strings]}."""
    head, cols = None, {}
    for line in open(path):
        if line.startswith("#"):
            head = [w.split("[")[0] for w in line[1:].split()]
            cols = {h: [] for h in head}
            continue
        for h, v in zip(head, line.split()):
            cols[h].append(v)
    return cols


def extxyz_frames(path):
    fr, lines, i = [], open(path).read().split("\n"), 0
    while i < len(lines) and lines[i].strip():
        n = int(lines[i])
        fr.append((lines[i + 1], lines[i + 2:i + 2 + n]))
        i += 2 + n
    return fr


OUTS = ["--set", "output.extxyz.every=4e-3", "--set", "output.vtk.every=4e-3",
        "--set", "output.pdb.every=4e-3", "--set", "output.deposit.file=deposit.csv",
        "--set", "output.xyz.every=0.012", "--quiet"]

# 1. two independent jets and the single jet
dm = tmpdir("mj-free2")
code, _, err = run(["--config", FREE, "--set", "run.output_dir=" + dm,
                    "--set", "output.statdat.keys=" + keys_for(2)] + OUTS)
t.check(code == 0, "two free jets run: %s" % err[-800:])
single_ini = os.path.join(tmpdir("mj-free1-ini"), "single.ini")
txt = open(FREE).read()
open(single_ini, "w").write(re.sub(r"^\[nozzle_array\]\n[^\[]*", "", txt, flags=re.M))
ds = tmpdir("mj-free1")
code, _, err = run(["--config", single_ini, "--set", "run.output_dir=" + ds,
                    "--set", "output.statdat.keys=" + " ".join(KEYS + [k + ".1" for k in KEYS[1:]])]
                   + OUTS)
t.check(code == 0, "the single jet runs: %s" % err[-800:])
M = columns(os.path.join(dm, "statout.dat"))
S = columns(os.path.join(ds, "statout.dat"))
same = [k for k in KEYS[1:] if M[k + ".1"] == S[k]]
t.check(len(same) == len(KEYS) - 1,
        "jet 1's keys are the single jet's, as printed: %d of %d identical (differ: %s)"
        % (len(same), len(KEYS) - 1, [k for k in KEYS[1:] if k not in same]))
t.check(all(S[k + ".1"] == S[k] for k in KEYS[1:]), "a run of one jet: KEY.1 is KEY")
rows = len(M["t"])
t.check(rows == 13, "13 rows (0 .. 12 ms): %d" % rows)
fl = lambda c, k: [float(v) for v in c[k]]
worst = {}
for k in ("x", "z", "yz", "angl", "vn", "lp", "rc", "mxst", "n", "f", "nland", "curn"):
    a, b = fl(M, k + ".1"), fl(M, k + ".2")
    worst[k] = max(abs(u - v) / max(abs(u), 1e-300) for u, v in zip(a, b))
print("jet 2 against jet 1, largest relative difference: " +
      ", ".join("%s %.1e" % kv for kv in worst.items()))
t.check(max(worst.values()) <= 1e-9, "jet 2 is jet 1 moved by 3 cm (keys to 1e-9): %.2e"
        % max(worst.values()))
y1, y2 = fl(M, "y.1"), fl(M, "y.2")
t.check(max(abs(b - a - 3.0) for a, b in zip(y1, y2)) < 1e-12, "y.2 = y.1 + 3 cm")
t.check(fl(M, "yz.1")[-1] > 1e-4, "the tips have left the axis (yz.1 %.2e cm)" % fl(M, "yz.1")[-1])
for i in range(rows):
    v = {k: float(M[k][i]) for k in M}
    for k in ("n", "f", "l", "curn", "curc", "mfc", "mjet", "mins", "mcol", "nland"):
        s = v[k + ".1"] + v[k + ".2"]
        if abs(v[k] - s) > 1e-12 * max(abs(s), 1e-300):
            t.check(False, "row %d: %s = %g, the sum of the jets' %g" % (i, k, v[k], s))
    for k in ("vn", "lp"):
        m = 0.5 * (v[k + ".1"] + v[k + ".2"])
        if abs(v[k] - m) > 1e-12 * max(abs(m), 1e-300):
            t.check(False, "row %d: %s = %g, the jets' mean %g" % (i, k, v[k], m))
    lead = 1 if v["x.1"] >= v["x.2"] else 2
    for k in ("x", "y", "z", "yz", "angl"):
        if v[k] != v["%s.%d" % (k, lead)]:
            t.check(False, "row %d: %s of the leading jet %d" % (i, k, lead))
    if v["mxst"] != max(v["mxst.1"], v["mxst.2"]):
        t.check(False, "row %d: mxst the largest of the jets'" % i)
t.check(float(M["nland"][-1]) > 100, "beads landed: %s" % M["nland"][-1])

# extxyz
FM = extxyz_frames(os.path.join(dm, "traj.extxyz"))
FS = extxyz_frames(os.path.join(ds, "traj.extxyz"))
t.check(len(FM) == len(FS) == 4, "4 extxyz frames each (%d, %d)" % (len(FM), len(FS)))
t.check(all(c.startswith("Properties=") and ":jet:I:1 " in c for c, _ in FM),
        "the jets' frames end their Properties with jet:I:1")
t.check(not any(":jet:" in c for c, _ in FS), "the single jet's frames have no jet property")
ok = True
for (cm, rm), (cs, rs) in zip(FM, FS):
    j1 = [r.rsplit(" ", 1)[0] for r in rm if r.endswith(" 1")]
    j2 = [r for r in rm if r.endswith(" 2")]
    ok &= j1 == rs and len(j2) == len(rs) and len(j1) + len(j2) == len(rm)
    ok &= rm[:len(j1)] == [r + " 1" for r in j1]  # jet 1 first, then jet 2
t.check(ok, "extxyz: jet 1's rows are the single jet's, then jet 2's as many")

# VTK: one polyline per jet, point data jet
vtp = open(os.path.join(dm, "jet_000003.vtp")).read()
npts = int(re.search(r'NumberOfPoints="(\d+)"', vtp).group(1))
t.check('NumberOfLines="2"' in vtp, "VTK: two polylines")
jets = [int(v) for v in re.search(r'Name="jet" format="ascii">([^<]*)<', vtp).group(1).split()]
conn = [int(v) for v in re.search(r'Name="connectivity" format="ascii">([^<]*)<', vtp).group(1).split()]
offs = [int(v) for v in re.search(r'Name="offsets" format="ascii">([^<]*)<', vtp).group(1).split()]
n1 = jets.count(1)
t.check(len(jets) == npts and jets == [1] * n1 + [2] * (npts - n1), "VTK: point data jet, 1s then 2s")
t.check(conn == list(range(npts)) and offs == [n1, npts],
        "VTK: the lines end at jet 1's last point and at the last point (%s)" % offs)
t.check(not re.search(r'Name="jet"', open(os.path.join(ds, "jet_000003.vtp")).read()),
        "VTK of one jet: no point data jet")

# PDB/PSF
pdb = open(os.path.join(dm, "frame000003.pdb")).read().split("\n")
atoms = [l for l in pdb if l.startswith("ATOM")]
chain = [l[21] for l in atoms]
na = chain.count("A")
t.check(chain == ["A"] * na + ["B"] * (len(atoms) - na) and na == n1,
        "PDB: chain A for jet 1 (%d), B for jet 2" % na)
conect = [tuple(int(l[6 + 5 * i:11 + 5 * i]) for i in range(2)) for l in pdb if l.startswith("CONECT")]
t.check(len(conect) == len(atoms) - 2 and (na, na + 1) not in conect, "PDB: no CONECT across the jets")
psf = open(os.path.join(dm, "frame000003.psf")).read()
segs = re.findall(r"^\s+\d+ (J\d+)\s", psf, re.M)
t.check(segs == ["J1"] * na + ["J2"] * (len(atoms) - na), "PSF: segments J1 and J2")
nb = int(re.search(r"(\d+) !NBOND", psf).group(1))
bonds = [int(v) for v in psf.split("!NBOND: bonds\n")[1].split()]
pairs = list(zip(bonds[0::2], bonds[1::2]))
t.check(nb == len(atoms) - 2 and len(pairs) == nb and (na, na + 1) not in pairs,
        "PSF: %d bonds, none across the jets" % nb)

# deposit
def deposit(d):
    lines = open(os.path.join(d, "deposit.csv")).read().split("\n")
    return [l for l in lines if l.startswith("#")], lines[4], [l for l in lines[5:] if l]

hm, colm, rowm = deposit(dm)
hs, cols, rows1 = deposit(ds)
t.check(colm == cols + ",jet" and "jet: the nozzle it came from" in hm[0] and len(hm) == len(hs),
        "deposit: a jet column, explained in the first line")
d1 = [r.rsplit(",", 1)[0] for r in rowm if r.endswith(",1")]
cnt2 = sum(1 for r in rowm if r.endswith(",2"))
t.check(d1 == rows1, "deposit: jet 1's rows are the single jet's (%d rows)" % len(rows1))
t.check(len(d1) == int(float(M["nland.1"][-1])) and cnt2 == int(float(M["nland.2"][-1])),
        "deposit: rows per jet = nland.1, nland.2 (%d, %d)" % (len(d1), cnt2))
t.check("jet" not in cols, "deposit of one jet: no jet column")
gp = open(os.path.join(dm, "mat.gp")).read()
t.check("mat_jets.png" in gp and "coloured by jet" in gp, "the mat script draws the landings by jet")

# 2. three interacting jets
LINE3 = os.path.join(SRC, "configs", "multijet-line3.ini")
d3 = tmpdir("mj-line3")
keys3 = "t x y z yz vn n curn " + " ".join("%s.%d" % (k, j) for k in ("x", "y", "z", "yz", "vn", "n", "curn")
                                             for j in (1, 2, 3))
code, _, err = run(["--config", LINE3, "--set", "run.final_time=1.5e-3", "--set", "run.timestep=2e-7",
                    "--set", "run.print_time=5e-4", "--set", "run.output_dir=" + d3,
                    "--set", "output.statdat.keys=" + keys3, "--set", "output.extxyz.every=5e-4",
                    "--quiet"])
t.check(code == 0, "three jets run: %s" % err[-800:])
h, R = read_table(os.path.join(d3, "statout.dat"))
c = lambda row, k: row[h.index(k)]
F3 = extxyz_frames(os.path.join(d3, "traj.extxyz"))
t.check(len(F3) == len(R) == 4, "4 rows and 4 frames (%d, %d)" % (len(R), len(F3)))
bad = []
for row, (_, beads) in zip(R, F3):
    for k in ("n", "curn"):
        s = sum(c(row, "%s.%d" % (k, j)) for j in (1, 2, 3))
        if abs(c(row, k) - s) > 1e-12 * max(abs(s), 1e-300):
            bad.append("%s sum" % k)
    if abs(c(row, "vn") - sum(c(row, "vn.%d" % j) for j in (1, 2, 3)) / 3) > 1e-12 * max(c(row, "vn"), 1):
        bad.append("vn mean")
    xs = [c(row, "x.%d" % j) for j in (1, 2, 3)]
    lead = xs.index(max(xs)) + 1
    for k in ("x", "y", "z", "yz"):
        if c(row, k) != c(row, "%s.%d" % (k, lead)):
            bad.append("%s of the leading jet" % k)
    for j in (1, 2, 3):
        first = next(b for b in beads if b.endswith(" %d" % j)).split()
        for q, col in (("x", 1), ("y", 2), ("z", 3)):
            if abs(float(first[col]) - c(row, "%s.%d" % (q, j))) > 1e-9 * max(abs(float(first[col])), 1e-3):
                bad.append("%s.%d against extxyz" % (q, j))
t.check(not bad, "three jets: all-jets keys from the per-jet ones, x.J y.J z.J = extxyz "
        "(%s)" % sorted(set(bad)))
t.check(c(R[-1], "x.2") > c(R[-1], "x.1") and c(R[-1], "x.2") > c(R[-1], "x.3"),
        "the middle jet leads (its neighbours hold the outer ones back)")

# 3. bad keys
for key, want in (("x.4", "jet 4, but the run has 3 jets"), ("nms.2", "'nms' has no value per jet"),
                  ("x.0", "jet 0, but the run has 3 jets"), ("xq.2", "unknown print key 'xq.2'")):
    code, out, err = run(["--config", LINE3, "--set", "output.statdat.keys=t " + key,
                          "--set", "run.output_dir=" + tmpdir("mj-bad")])
    msg = out + err
    t.check(code == 2 and want in msg and re.search(r"--set output.statdat.keys|multijet-line3.ini:\d+", msg),
            "bad key %s: exit 2 with where and '%s' (%d: %s)" % (key, want, code, msg.strip()[-300:]))
code, out, err = run(["--config", LINE3, "--set", "run.output_dir=" + tmpdir("mj-bad"),
                      "--set", "run.final_time=1e-7", "--set", "run.print_time=1e-7"])
t.check(code == 0, "multijet-line3.ini's own keys run")
src_bad = os.path.join(tmpdir("mj-badini"), "bad.ini")
open(src_bad, "w").write(open(LINE3).read().replace("keys = t x vn yz n curn curc", "keys = t x.2 yz.7"))
code, out, err = run(["--config", src_bad, "--set", "run.output_dir=" + tmpdir("mj-bad")])
line = next(i + 1 for i, l in enumerate(open(src_bad)) if "yz.7" in l)
t.check(code == 2 and ("bad.ini:%d: output.statdat.keys: print key 'yz.7'" % line) in out + err,
        "a key in the file: file:line:key (%s)" % (out + err).strip()[-300:])
t.finish()
