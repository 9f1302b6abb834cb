"""The visualisation outputs extxyz, vtk, pdb and plot on a short 3-D case
(the demo's PVP jet, insertion at a rotating nozzle) and on the 1-D case 1:

- golden files (tests/golden/outputs/): the first frames reproduce them, text
  byte for byte and numbers to a relative 1e-9;
- extxyz: every comment line parses as key=value pairs, Properties names as
  many columns as each atom line has, times and steps increase;
- vtk: every .vtp and the .pvd read back with xml.etree (not jetspin's
  writer): as many points as beads, every array with one tuple per point,
  one polyline through them, times in the .pvd increasing and equal to the
  frames';
- the frames agree with each other and with the `frames` XYZ output (an
  independent writer of the same atom rule): same bead count, positions;
  the blocked bead is left out (some frames have n atoms, not n+1);
- pdb/psf: the spec's format (§7.4), rebuilt here from the atom count;
- plot: the PNGs exist, are larger than a few kB, decode (zlib) to pictures
  with more than one colour and with coloured (data) pixels; a missing
  gnuplot is a configuration error before anything is written;
- 1-D: extxyz and vtk have y = z = 0.

The golden files are committed files, made once and checked by hand against
the format specs (and the readers' tests); a test run never writes them.
Rewriting them is a deliberate manual step: JS_REGEN_GOLDEN=1 makes this
script write them from the build it runs instead of comparing, and then end
as skipped (exit 77), never as passed, so that a run with the variable set
(an exported shell variable reaching ctest) cannot pass by comparing a build
with itself. Review the diff of tests/golden/ before committing it.
"""
import glob
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
GOLDEN = os.path.join(SRC, "tests", "golden", "outputs")
REGEN = os.environ.get("JS_REGEN_GOLDEN") == "1"
RTOL = 1e-9

# The demo's case (configs/demo.ini) written here, so that edits of the demo
# do not move the golden files; frames every 2e-5 s catch a blocked bead.
CASE3D = """
[run]
model = 3d
final_time = 5e-4
timestep = 1e-8
print_time = 2e-5
seed = 317

[jet]
initial_length = 0.02
points = 1
nozzle_radius = 0.005
nozzle_velocity = 0.282942121
density_mass = 0.839253525
density_charge = 44000
viscosity = 20
elastic_modulus = 50000
collector_distance = 16

[field]
potential = 30.02076857

[force.coulomb]
plugin = coulomb_direct

[force.viscoelastic]

[force.surface_tension]
tension = 21.133

[force.gravity]

[nozzle]
plugin = rotating
frequency = 1e4
amplitude = 1e-3
insert = yes

[collector]
plugin = plane

[integrator]
plugin = heun

[output.statdat]
keys = t n

[output.extxyz]

[output.vtk]

[output.frames]
every = 2e-5

[output.pdb]
every = 1e-4
rescale = 100

[output.plot]
every = 2.5e-4
keys = x yz n lp
"""

# Manual case 1 (configs/case1.ini), 2e-4 s of it.
CASE1D = """
[run]
model = 1d
timestep = 1e-8
final_time = 2e-4
print_time = 1e-4

[jet]
points = 1
initial_length = 0.319
nozzle_radius = 0.015
density_mass = 0.818912288
density_charge = 3761.26389
viscosity = 100
elastic_modulus = 10000
collector_distance = 200

[field]
potential = 277.8141

[force.coulomb]
plugin = coulomb_direct

[force.viscoelastic]

[integrator]
plugin = heun

[output.statdat]
keys = t n

[output.extxyz]

[output.vtk]
prefix = vtk/jet_

[output.pdb]
every = 1e-4

[output.plot]
keys = xs sts vxs
"""


def jetspin(ini, name, extra=()):
    out = tmpdir(name)
    cfg = os.path.join(out, "case.ini")
    with open(cfg, "w") as f:
        f.write(ini)
    code, so, err = run(["--config", cfg, "--quiet", "--set", "run.output_dir=" + out]
                        + list(extra))
    t.check(code == 0, "%s runs: %s" % (name, err.strip()))
    return out


def read(path):
    with open(path) as f:
        return f.read()


# ---- golden files -----------------------------------------------------------

NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def same_line(got, exp):
    """Equal bytes around the numbers, integers equal, the other numbers
    equal to RTOL (the last digits may differ between machines)."""
    if got == exp:
        return True
    if NUMBER.sub("#", got) != NUMBER.sub("#", exp):
        return False
    for a, b in zip(NUMBER.findall(got), NUMBER.findall(exp)):
        if a == b:
            continue
        if not re.search(r"[.eE]", a + b):
            return False  # integers: counts, indices, steps
        x, y = float(a), float(b)
        if abs(x - y) > RTOL * max(abs(x), abs(y)):
            return False
    return True


def golden(text, name, exact=False):
    """Compares text with the golden file name (byte for byte if exact)."""
    path = os.path.join(GOLDEN, name)
    if REGEN:
        os.makedirs(GOLDEN, exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
        print("wrote " + path)
        return
    if not t.check(os.path.exists(path), "golden file %s exists" % name):
        return
    exp = read(path).split("\n")
    got = text.split("\n")
    bad = [i for i, (a, b) in enumerate(zip(got, exp))
           if a != b and (exact or not same_line(a, b))]
    ok = len(got) == len(exp) and not bad
    where = ("line %d: got %r, expected %r" % (bad[0] + 1, got[bad[0]], exp[bad[0]])
             if bad else "%d lines, expected %d" % (len(got), len(exp)))
    t.check(ok, "%s reproduces tests/golden/outputs/%s (%s)" % (name, name, where))


# ---- extended XYZ -----------------------------------------------------------

KV = re.compile(r'\s*([A-Za-z_][A-Za-z0-9_-]*)=("[^"]*"|\S+)')
TYPES = {"S": str, "R": float, "I": int, "L": lambda s: s in ("T", "True", "1")}


def parse_comment(line):
    """key=value pairs of an extended XYZ comment line, or None."""
    pairs, pos = {}, 0
    while pos < len(line.rstrip()):
        m = KV.match(line, pos)
        if not m:
            return None
        pairs[m.group(1)] = m.group(2).strip('"')
        pos = m.end()
    return pairs


def read_extxyz(path, label):
    """Frames as dicts: time, step, atoms (list of dicts by property)."""
    lines = read(path).split("\n")
    frames, i = [], 0
    while i < len(lines) and lines[i].strip():
        n = int(lines[i])
        kv = parse_comment(lines[i + 1])
        if not t.check(kv is not None and "Properties" in kv and "Time" in kv and "Step" in kv,
                       "%s: comment line %d is key=value pairs with Properties, Time, Step: %r"
                       % (label, i + 2, lines[i + 1])):
            return frames
        words = kv["Properties"].split(":")
        props = [(words[k], words[k + 1], int(words[k + 2])) for k in range(0, len(words), 3)]
        ncol = sum(p[2] for p in props)
        if len(frames) == 0:
            t.check(len(words) % 3 == 0 and [p[0] for p in props] ==
                    ["species", "pos", "radius", "stress", "velo", "charge", "masses", "momenta"]
                    and ncol == 14,
                    "%s: Properties names species pos radius stress velo charge masses momenta (%s)"
                    % (label, kv["Properties"]))
        atoms, bad = [], 0
        for line in lines[i + 2:i + 2 + n]:
            cols = line.split()
            if len(cols) != ncol:
                bad += 1
                continue
            a, c = {}, 0
            for name, typ, width in props:
                vals = [TYPES[typ](v) for v in cols[c:c + width]]
                a[name] = vals if width > 1 else vals[0]
                c += width
            atoms.append(a)
        t.check(bad == 0 and len(atoms) == n,
                "%s: frame at line %d has %d atom lines of %d columns (%d bad)"
                % (label, i + 1, n, ncol, bad))
        frames.append({"time": float(kv["Time"]), "step": int(kv["Step"]), "atoms": atoms,
                       "text": "\n".join(lines[i:i + 2 + n]) + "\n"})
        i += n + 2
    return frames


# ---- VTK ----------------------------------------------------------------------

def read_vtp(path, label):
    """(points, arrays by name, connectivity, offsets) of a .vtp, or None."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        t.check(False, "%s: %s is well-formed XML: %s" % (label, path, e))
        return None
    piece = root.find("PolyData/Piece")
    if not t.check(root.get("type") == "PolyData" and piece is not None,
                   "%s: %s is a PolyData file" % (label, path)):
        return None
    n = int(piece.get("NumberOfPoints"))

    def values(da):
        return [float(v) for v in (da.text or "").split()]

    pts = values(piece.find("Points/DataArray"))
    arrays = {}
    for da in piece.findall("PointData/DataArray"):
        nc = int(da.get("NumberOfComponents", "1"))
        v = values(da)
        t.check(len(v) == n * nc, "%s: %s array %s has %d tuples of %d (points %d)"
                % (label, os.path.basename(path), da.get("Name"), len(v) // nc, nc, n))
        arrays[da.get("Name")] = [v[k * nc:(k + 1) * nc] if nc > 1 else v[k] for k in range(n)]
    conn = [int(v) for v in values(piece.find("Lines/DataArray[@Name='connectivity']"))]
    offs = [int(v) for v in values(piece.find("Lines/DataArray[@Name='offsets']"))]
    t.check(len(pts) == 3 * n, "%s: %s has %d points" % (label, path, n))
    t.check(set(arrays) == {"radius", "stress", "velocity", "charge"},
            "%s: PointData arrays %s" % (label, sorted(arrays)))
    lines = int(piece.get("NumberOfLines"))
    t.check((lines == 1 and conn == list(range(n)) and offs == [n]) or
            (n < 2 and lines == 0 and not conn and not offs),
            "%s: %s has one polyline through its %d points" % (label, path, n))
    return [pts[3 * k:3 * k + 3] for k in range(n)], arrays


def read_pvd(path, label):
    root = ET.parse(path).getroot()
    sets = root.findall("Collection/DataSet")
    t.check(root.get("type") == "Collection" and sets, "%s: %s is a collection" % (label, path))
    return [(float(d.get("timestep")), d.get("file")) for d in sets]


# ---- PNG ---------------------------------------------------------------------

def png_pixels(path):
    """(width, height, rows of pixel tuples) of an 8-bit non-interlaced PNG."""
    data = read_bytes(path)
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, ctype, _, _, interlace = ihdr
    if depth != 8 or interlace:
        raise ValueError("depth %d, interlace %d: not decoded here" % (depth, interlace))
    bpp = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append([tuple(line[k:k + bpp]) for k in range(0, stride, bpp)])
        prev = line
    return w, h, ctype, rows


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def check_png(path, label, size=None):
    if not t.check(os.path.exists(path), "%s: %s exists" % (label, path)):
        return
    t.check(os.path.getsize(path) > 4000, "%s: %s has %d bytes" % (label, path, os.path.getsize(path)))
    try:
        w, h, ctype, rows = png_pixels(path)
    except (ValueError, zlib.error, struct.error, KeyError, TypeError) as e:
        t.check(False, "%s: %s decodes: %s" % (label, path, e))
        return
    if size:
        t.check((w, h) == size, "%s: %s is %dx%d, expected %dx%d" % ((label, path, w, h) + size))
    colours = set()
    mixed = coloured = 0
    for r in rows:
        s = set(r)
        colours |= s
        mixed += len(s) > 1
        if ctype in (2, 6):
            coloured += sum(1 for p in r if max(p[:3]) - min(p[:3]) > 60)
    t.check(len(colours) > 2 and mixed > h // 4,
            "%s: %s is not blank (%d colours, %d of %d rows not uniform)"
            % (label, path, len(colours), mixed, h))
    if ctype in (2, 6):
        t.check(coloured > 50, "%s: %s shows data in colour (%d coloured pixels)"
                % (label, path, coloured))


# ---- PDB / PSF as spec §7.4 describes them ------------------------------------------------

def spec_psf(n):
    """The PSF the format (and MDAnalysis's reader) needs: '!NTITLE' with its
    count of title lines, then !NATOM and !NBOND."""
    s = ("PSF\n\n       1 !NTITLE\n REMARKS jetspin jet, one bead per atom, "
         "coordinates in the pdb file\n\n%8d !NATOM\n" % n)
    for i in range(1, n + 1):
        s += "%8d PROT %-4d ALA  C    C      0.000000       12.0110           0\n" % (i, i)
    s += "\n%8d !NBOND: bonds\n" % (n - 1)
    ints = []
    for k in range(1, n):
        ints += [k, k + 1]
    for k in range(0, len(ints), 8):
        s += "".join("%8d" % v for v in ints[k:k + 8]) + "\n"
    return s


# the PDB columns: serial 7-11, name 13-16, residue 18-20, chain 22, residue
# number 23-26, x y z 31-54 (f8.3), occupancy, B factor, element 77-78
PDB_LINE = re.compile(r"^ATOM  ([ \d]{5})  C   ALA A([ \d]{4})    ([ \-\d.]{8})([ \-\d.]{8})"
                      r"([ \-\d.]{8})  1\.00  0\.00           C$")


def check_pdb(out, number, atoms, scale, label):
    base = os.path.join(out, "frame%06d" % number)
    if not t.check(os.path.exists(base + ".pdb") and os.path.exists(base + ".psf"),
                   "%s: frame%06d.pdb and .psf exist" % (label, number)):
        return
    lines = read(base + ".pdb").split("\n")
    n = len(atoms)
    conect = ["CONECT%5d%5d" % (k, k + 1) for k in range(1, n)]
    t.check(lines[n:] == conect + ["END", ""],
            "%s: frame%06d.pdb has %d ATOM lines, then %d CONECT and END: %r"
            % (label, number, n, n - 1, lines[n:n + 2]))
    ok = True
    for k, (line, a) in enumerate(zip(lines, atoms)):
        m = PDB_LINE.match(line)
        ok = ok and bool(m) and int(m.group(1)) == k + 1 and int(m.group(2)) == k + 1
        if m:
            for c in range(3):
                # written with 3 decimals: half a unit of the last one
                ok = ok and abs(float(m.group(3 + c)) - a["pos"][c] * scale) <= 0.00051
    t.check(ok, "%s: frame%06d.pdb lines follow the PDB columns with the beads' positions x %g"
            % (label, number, scale))
    t.check(read(base + ".psf") == spec_psf(n),
            "%s: frame%06d.psf is the PSF of %d atoms" % (label, number, n))


def read_xyz_frame(path):
    lines = read(path).split("\n")
    n = int(lines[0])
    return [[float(v) for v in l.split()[1:4]] for l in lines[2:2 + n]]


def close(a, b, tol):
    return all(abs(x - y) <= tol * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))


# ==== the 3-D case ===================================================================

out = jetspin(CASE3D, "outputs3d")
label = "3-D"
frames = read_extxyz(os.path.join(out, "traj.extxyz"), label)
t.check(len(frames) == 26, "%s: %d extxyz frames (t = 0, 2e-5 .. 5e-4 s)" % (label, len(frames)))
t.check(all(abs(f["time"] - 2e-5 * k) < 1e-12 for k, f in enumerate(frames)) and
        all(b["step"] > a["step"] for a, b in zip(frames, frames[1:])),
        "%s: extxyz Time = k * 2e-5 s, Step increasing" % label)
t.check(all(f["atoms"][-1]["species"] == "N" and
            all(a["species"] in ("C", "O") for a in f["atoms"][:-1]) for f in frames),
        "%s: species C/O for the jet, N for the last atom (the nozzle)" % label)
t.check(all(a["radius"] > 0 and a["charge"] > 0 for f in frames for a in f["atoms"]),
        "%s: radii and charges positive" % label)
# ASE's get_velocities() is momenta / masses: they must give velo back
# (the columns are written with 11 digits: 1e-9 relative)
t.check(all(a["masses"] > 0 and close([p / a["masses"] for p in a["momenta"]], a["velo"], 1e-9)
            for f in frames for a in f["atoms"]),
        "%s: extxyz momenta / masses = velo" % label)
if frames:
    golden(frames[0]["text"], "demo3d_frame0.extxyz")

# bead counts: statdat n counts every bead but the nozzle, the blocked one too
header, rows = read_table(os.path.join(out, "statout.dat"))
ncol = header.index("n")
counts = [len(f["atoms"]) for f in frames]
nvals = [int(r[ncol]) for r in rows]
t.check(len(nvals) == len(counts) and all(c in (n, n + 1) for c, n in zip(counts, nvals)),
        "%s: extxyz atoms = n or n+1 (statdat n %s, atoms %s)" % (label, nvals, counts))
t.check(any(c == n for c, n in zip(counts, nvals)) and any(c == n + 1 for c, n in zip(counts, nvals)),
        "%s: frames with a blocked bead (left out) and without" % label)
for k in range(1, len(frames)):
    path = os.path.join(out, "frame%06d.xyz" % k)
    if not os.path.exists(path):
        t.check(False, "%s: frames output wrote %s" % (label, path))
        break
    ref = read_xyz_frame(path)
    got = [a["pos"] for a in frames[k]["atoms"]]
    if not t.check(len(ref) == len(got) and all(close(a, b, 6e-5) for a, b in zip(got, ref)),
                   "%s: extxyz frame %d matches frame%06d.xyz (%d vs %d atoms)"
                   % (label, k, k, len(got), len(ref))):
        break

# VTK
pvd = read_pvd(os.path.join(out, "jet.pvd"), label)
vtps = sorted(glob.glob(os.path.join(out, "jet_*.vtp")))
t.check(len(pvd) == len(vtps) == len(frames), "%s: %d .pvd entries, %d .vtp files, %d frames"
        % (label, len(pvd), len(vtps), len(frames)))
t.check(all(b[0] > a[0] for a, b in zip(pvd, pvd[1:])), "%s: .pvd times increase" % label)
t.check(all(abs(p[0] - f["time"]) <= 1e-12 for p, f in zip(pvd, frames)),
        "%s: .pvd times are the frames' times" % label)
t.check(not glob.glob(os.path.join(out, "*.tmp")), "%s: no temporary file left" % label)
for k, ((time, name), f) in enumerate(zip(pvd, frames)):
    t.check(name == "jet_%06d.vtp" % k, "%s: .pvd entry %d names %s" % (label, k, name))
    r = read_vtp(os.path.join(out, name), label)
    if not r:
        continue
    pts, arr = r
    atoms = f["atoms"]
    same = (len(pts) == len(atoms) and
            all(close(p, a["pos"], 1e-9) for p, a in zip(pts, atoms)) and
            all(close([arr["radius"][i], arr["stress"][i], arr["charge"][i]] + arr["velocity"][i],
                      [a["radius"], a["stress"], a["charge"]] + a["velo"], 1e-9)
                for i, a in enumerate(atoms)))
    t.check(same, "%s: %s has the beads and values of extxyz frame %d" % (label, name, k))
golden(read(os.path.join(out, "jet_000000.vtp")), "demo3d_jet_000000.vtp")

# PDB / PSF: every 1e-4 s, no frame at t = 0, coordinates in cm x 100
t.check(not os.path.exists(os.path.join(out, "frame000000.pdb")), "%s: no pdb frame at t = 0" % label)
for k in range(1, 6):
    check_pdb(out, k, frames[5 * k]["atoms"] if len(frames) > 5 * k else [], 100.0, label)

# pictures: at 0, 2.5e-4, 5e-4 s and at the end
for step in (0, 25000, 50000):
    check_png(os.path.join(out, "jet_%010d.png" % step), label, (1200, 500))
check_png(os.path.join(out, "jet.png"), label, (1200, 500))
check_png(os.path.join(out, "stats.png"), label, (1200, 1000))
t.check(os.path.exists(os.path.join(out, "jet.gp")) and "$jet << EOD" in read(os.path.join(out, "jet.gp")),
        "%s: jet.gp kept with its data" % label)

# ==== the 1-D case ===================================================================

out = jetspin(CASE1D, "outputs1d")
label = "1-D"
frames = read_extxyz(os.path.join(out, "traj.extxyz"), label)
t.check(len(frames) == 3 and [f["step"] for f in frames] == [0, 10000, 20000],
        "%s: extxyz frames at steps 0, 10000, 20000 (print times)" % label)
t.check(all(a["pos"][1] == 0 and a["pos"][2] == 0 and a["velo"][1] == 0 and a["velo"][2] == 0
            for f in frames for a in f["atoms"]), "%s: extxyz y = z = vy = vz = 0" % label)
if frames:
    golden(frames[0]["text"], "case1_frame0.extxyz")
pvd = read_pvd(os.path.join(out, "jet.pvd"), label)
t.check([p[1] for p in pvd] == ["vtk/jet_%06d.vtp" % k for k in range(3)],
        "%s: .pvd names the frames in the subfolder vtk/" % label)
for (time, name), f in zip(pvd, frames):
    r = read_vtp(os.path.join(out, name), label)
    if r:
        pts, arr = r
        t.check(len(pts) == len(f["atoms"]) == 2 and all(p[1] == 0 and p[2] == 0 for p in pts) and
                all(v[1] == 0 and v[2] == 0 for v in arr["velocity"]),
                "%s: %s has 2 points with y = z = 0" % (label, name))
golden(read(os.path.join(out, "vtk", "jet_000000.vtp")), "case1_jet_000000.vtp")
golden(read(os.path.join(out, "jet.pvd")), "case1_jet.pvd")
check_pdb(out, 1, frames[1]["atoms"] if len(frames) > 1 else [], 10.0, label)  # the default rescale for a 200 cm collector
golden(read(os.path.join(out, "frame000001.pdb")), "case1_frame000001.pdb", exact=True)
golden(read(os.path.join(out, "frame000001.psf")), "case1_frame000001.psf", exact=True)
check_png(os.path.join(out, "jet.png"), label, (1200, 500))
check_png(os.path.join(out, "stats.png"), label, (1200, 1000))
t.check(not glob.glob(os.path.join(out, "jet_*.png")), "%s: no jet_<step>.png without every" % label)

# ==== a missing gnuplot is refused before the run ========================================

out = tmpdir("outputs-nognuplot")
cfg = os.path.join(out, "case.ini")
with open(cfg, "w") as f:
    f.write(CASE1D)
res = os.path.join(out, "res")
code, so, err = run(["--config", cfg, "--quiet", "--set", "run.output_dir=" + res,
                     "--set", "output.plot.gnuplot=/nonexistent/gnuplot"])
t.check(code == 2 and "[output.plot]" in err and "cannot run gnuplot" in err and "gnuplot-nox" in err,
        "missing gnuplot: exit status 2 with a clear message (%d, %r)" % (code, err.strip()))
t.check(not os.path.isdir(res) or not os.listdir(res),
        "missing gnuplot: nothing written (%s)" % (os.listdir(res) if os.path.isdir(res) else ""))
t.check("No such file or directory" in err, "missing gnuplot: the reason is named (%r)" % err.strip())

# ==== gnuplot = is a program, run without a shell =======================================
# Through a shell this would run gnuplot and then touch the file.
pwned = os.path.join(out, "pwned")
code, so, err = run(["--config", cfg, "--quiet", "--set", "run.output_dir=" + res,
                     "--set", "output.plot.gnuplot=gnuplot --version; touch " + pwned])
t.check(code == 2 and "cannot run gnuplot" in err,
        "gnuplot with shell syntax: refused as a program that does not exist (%d, %r)" % (code, err.strip()))
t.check(not os.path.exists(pwned), "gnuplot = ...: the rest of the line was run by a shell")
# traj.xyz keeps maxnum atoms per frame: a longer jet is warned about once, with its count
d = tmpdir("maxnum")
code, so, err = run(["--config", os.path.join(SRC, "configs", "demo.ini"), "--set", "run.final_time=1e-3",
                     "--set", "output.xyz.maxnum=5", "--set", "output.xyz.every=2e-4",
                     "--set", "run.output_dir=" + os.path.join(d, "o")])
warns = [l for l in so.splitlines() if "more than maxnum" in l]
t.check(code == 0 and len(warns) == 1 and
        re.search(r"warning: \[output\.xyz\] t = 0\.0004 s: the jet has 8 beads \(nozzle included\), "
                  r"more than maxnum = 5: traj\.xyz keeps the 5 from the leading bead", warns[0]),
        "traj.xyz past maxnum: one warning with the count: %r" % warns)
if REGEN:
    # nothing was compared: report the run as skipped, not passed
    print("JS_REGEN_GOLDEN=1: golden files rewritten from this build, not compared; "
          "review 'git diff tests/golden' before committing")
    sys.exit(77)
t.finish()
