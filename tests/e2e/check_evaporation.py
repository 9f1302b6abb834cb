"""A drying jet (the evaporation force, docs/model.md "Evaporation"): the
demo's jet over a 0.3 cm gap with 6 % polymer at 16.5 % humidity, beads
inserted at the nozzle, remeshed by akima and removed at the collector.
Checks: the polymer mass in the jet plus the collected polymer equals the
inserted polymer to 1e-12 relative at every print (mjet + mcol = mins; the
polymer is cp0 times the solution mass the core keeps); the solvent lost
in the jet plus the solvent lost by collected beads never exceeds the
inserted solvent; every bead keeps V/V0 at or above the floor (polymer
fraction at most the solid fraction); no NaN; a checkpoint halfway and
--restart give the same bytes and the same balance; the legacy directives
convert to INI that the reader accepts."""
import math
import os
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
work = tmpdir("evaporation")
T = 2e-3
CP0, SF = 0.06, 0.9
KEYS = "t n nref mjet mcol mins solvent_lost solvent_lost_collected evf cpc drc mut"
BASE = ["--config", os.path.join(SRC, "configs", "demo.ini"),
        "--set", "run.final_time=%g" % T, "--set", "run.print_time=5e-5",
        "--set", "jet.collector_distance=0.3", "--set", "field.potential=2.25",
        "--set", "air.viscosity=0.15",
        "--set", "force.evaporation.polymer_fraction=%g" % CP0,
        "--set", "force.evaporation.relative_humidity=0.165",
        "--set", "force.evaporation.solid_fraction=%g" % SF,
        "--set", "remesh.plugin=akima", "--set", "remesh.threshold=0.03",
        "--set", "output.statdat.keys=" + KEYS,
        "--set", "output.extxyz.every=%g" % (T / 4)]


def table(out):
    hdr, rows = read_table(os.path.join(out, "statout.dat"))
    return {k: [r[i] for r in rows] for i, k in enumerate(hdr)}


def balance(c):
    """largest |mjet + mcol - mins| / mins over the prints"""
    return max(abs(a + b - m) / m for a, b, m in zip(c["mjet"], c["mcol"], c["mins"]))


def frames(out):
    """polymer_fraction of every bead of every extxyz frame"""
    cps, col = [], None
    for line in open(os.path.join(out, "traj.extxyz")):
        w = line.split()
        if line.startswith("Lattice") or "Properties=" in line:
            props = line.split("Properties=")[1].split()[0].split(":")
            names = props[0::3]
            widths = [int(x) for x in props[2::3]]
            col, k = None, 0
            for nm, wd in zip(names, widths):
                if nm == "polymer_fraction":
                    col = k
                k += wd
            continue
        if col is not None and len(w) > col:
            try:
                cps.append(float(w[col]))
            except ValueError:
                pass
    return cps


full = os.path.join(work, "full")
code, _, err = run(BASE + ["--set", "run.output_dir=" + full])
t.check(code == 0, "run: exit %d: %s" % (code, err[-800:]))
c = table(full)
b = balance(c)
print("balance %.2e over %d prints; %d remeshes; collected mass %.3g g of %.3g g inserted"
      % (b, len(c["t"]), c["nref"][-1], c["mcol"][-1], c["mins"][-1]))
# measured: 4.1e-16
t.check(b < 1e-14, "polymer in the jet + collected = inserted: off by %.2e" % b)
t.check(c["nref"][-1] > 0 and c["mcol"][-1] > 0 and c["mins"][-1] > c["mins"][0],
        "insertion, remeshing and removal all happened (nref %g, mcol %g)"
        % (c["nref"][-1], c["mcol"][-1]))
# solvent: (1 - cp0) of the inserted volume; the evaporated volume (in the
# jet and on collected beads) is positive and below the inserted solvent
rho = 0.839253525
lost = [a + b for a, b in zip(c["solvent_lost"], c["solvent_lost_collected"])]
inserted = [(1 - CP0) * m / rho for m in c["mins"]]
t.check(lost[-1] > 0 and all(l <= s * (1 - CP0 / SF) / (1 - CP0) * (1 + 1e-12)
                             for l, s in zip(lost, inserted)),
        "evaporated solvent within what the floor allows of the inserted solvent")
t.check(all(x == x and abs(x) != math.inf for k in c for x in c[k]), "no NaN in statout.dat")
cps = frames(full)
t.check(len(cps) > 10, "per-bead polymer fraction in traj.extxyz (%d values)" % len(cps))
t.check(cps and max(cps) <= SF * (1 + 1e-12) and min(cps) >= CP0 * (1 - 1e-12),
        "every bead between cp0 and the solid fraction: %.6g .. %.6g"
        % (min(cps) if cps else 0, max(cps) if cps else 0))
t.check(c["mut"][-1] >= 1.0 and c["evf"][-1] > 0, "tip viscosity ratio and evaporated fraction")

# a checkpoint halfway, then --restart: the same bytes, the same balance
half = os.path.join(work, "half")
code, _, err = run(BASE + ["--set", "run.output_dir=" + half, "--set", "run.final_time=%g" % (T / 2),
                           "--set", "output.checkpoint.every=%g" % (T / 2)])
t.check(code == 0, "half run: %s" % err[-800:])
code, _, err = run(["--restart", os.path.join(half, "checkpoint.jsck"),
                    "--set", "run.final_time=%g" % T])
t.check(code == 0, "restart: %s" % err[-800:])
for f in ("statout.dat", "traj.extxyz"):
    a, bb = os.path.join(full, f), os.path.join(half, f)
    t.check(os.path.exists(bb) and open(a, "rb").read() == open(bb, "rb").read(),
            "T/2 + restart + T/2: %s identical" % f)
t.check(balance(table(half)) < 1e-14, "balance after the restart")

# the legacy directives: --convert writes INI the reader accepts
dat = os.path.join(SRC, "bench", "evaporation", "input.dat")
code, ini, err = run(["--convert", dat])
t.check(code == 0 and "[force.evaporation]" in ini and "relative_humidity = 0.165" in ini
        and "diffusivity = 0.242" in ini, "convert: %s" % err[-400:])
conv = os.path.join(work, "conv.ini")
open(conv, "w").write(ini)
code, _, err = run(["--config", conv, "--quiet", "--set", "run.final_time=1e-6", "--set", "run.print_time=1e-6",
                    "--set", "run.output_dir=" + os.path.join(work, "conv")])
t.check(code == 0, "the converted INI is accepted: %s" % err[-400:])
t.finish()
