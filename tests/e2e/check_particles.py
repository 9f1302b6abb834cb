"""Particle-laden jets (the particles force, docs/model.md "Particles"):
the demo's jet over a 0.3 cm gap with a particle of r = 1e-4 cm and
rho_p = 5 g/cm^3 every 0.04 cm of inserted jet (the issue's 0.5 cm would
place none in this short run: the spacing only sets how many). Checks:
without remeshing, the particle count on every bead is a whole number and
the count in the jet plus the collected count equals the number placed,
exactly, which is one on every second new bead (l_step = 0.02 cm); with
the akima remesher (the particle components are JS_BEAD_DISCRETE: moved
whole, never spread) every bead of every frame still carries a whole
number of particles and that many particle masses, the total mass
(solution and particles, in the jet and collected) equals the inserted
mass to 5e-15 relative and the count balances exactly; a restart
continues bit for bit; `variable mass` converts. (The particle's
arc-length position through a remesh is checked in tests/test_akima.c,
test_discrete.)"""
import os
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
work = tmpdir("particles")
T = 2e-3
KEYS = ("t n nref mjet mcol mins particles particles_collected npi particle_mass "
        "particle_mass_collected mpi")
BASE = ["--config", os.path.join(SRC, "configs", "demo.ini"),
        "--set", "run.final_time=%g" % T, "--set", "run.print_time=5e-5",
        "--set", "jet.collector_distance=0.3", "--set", "field.potential=2.25",
        "--set", "force.particles.spacing=0.04", "--set", "force.particles.radius=1e-4",
        "--set", "force.particles.density=5", "--set", "output.statdat.keys=" + KEYS,
        "--set", "output.extxyz.every=%g" % (T / 4)]


def table(out):
    hdr, rows = read_table(os.path.join(out, "statout.dat"))
    return {k: [r[i] for r in rows] for i, k in enumerate(hdr)}


def case(name, extra):
    out = os.path.join(work, name)
    code, _, err = run(BASE + ["--set", "run.output_dir=" + out] + extra)
    t.check(code == 0, "%s: exit %d: %s" % (name, code, err[-800:]))
    return out, table(out)


def frames(out):
    """(particles, particle_mass) of every bead of every extxyz frame."""
    got, cols = [], None
    for line in open(os.path.join(out, "traj.extxyz")):
        if "Properties=" in line:
            props = line.split("Properties=")[1].split()[0].split(":")
            cols, k = {}, 0
            for nm, wd in zip(props[0::3], [int(x) for x in props[2::3]]):
                cols[nm] = k
                k += wd
            got.append([])
        elif len(line.split()) > 5 and cols is not None:
            f = line.split()
            got[-1].append((float(f[cols["particles"]]), float(f[cols["particle_mass"]])))
    return got


def whole(out, mp):
    """Beads (with a particle) checked, beads with a fractional count, beads
    whose added mass is not their count of particle masses (the file has 11
    digits)."""
    seen = frac = off = 0
    for fr in frames(out):
        for n, m in fr:
            seen += n != 0.0
            frac += n != round(n)
            off += abs(m - round(n) * mp) > 1e-9 * max(abs(m), mp)
    return seen, frac, off


# no remeshing: whole particles, an exact count
out, c = case("plain", [])
m_bead = c["mins"][0] / c["n"][0]  # one bead of the undeformed jet, g
seen = [round(m / m_bead) for m in c["mins"]]  # the initial bead and the inserted ones
exact = all(a + b == p for a, b, p in zip(c["particles"], c["particles_collected"], c["npi"]))
t.check(exact, "particles in the jet + collected = placed, exactly, at every print")
t.check(all(p == n // 2 for p, n in zip(c["npi"], seen)),
        "one particle every second new bead: %s placed on %s beads"
        % (c["npi"][-1], seen[-1]))
t.check(c["particles_collected"][-1] > 0 and c["npi"][-1] >= 10,
        "particles reached the collector (%g of %g)" % (c["particles_collected"][-1], c["npi"][-1]))
MP = c["mpi"][-1] / c["npi"][-1]  # one particle's added mass, g
seen, frac, off = whole(out, MP)
t.check(seen > 0 and frac == 0 and off == 0,
        "every bead carries a whole number of particles and their mass: %d of %d "
        "fractional, %d off" % (frac, seen, off))

# the remesher on: whole particles, the sums hold
out, c = case("remesh", ["--set", "remesh.plugin=akima", "--set", "remesh.threshold=0.03",
                         "--set", "output.extxyz.every=%g" % (T / 20)])
seen, frac, off = whole(out, MP)
print("remesh: %d beads with particles in %d frames: %d with a fractional count, "
      "%d with a mass not that many particles'" % (seen, len(frames(out)), frac, off))
t.check(seen > 0 and frac == 0,
        "remesh: every bead carries a whole number of particles (%d of %d fractional)"
        % (frac, seen))
t.check(off == 0, "remesh: every bead's added mass is its count of particle masses "
        "(%d of %d off)" % (off, seen))
tot = [a + b + x + y for a, b, x, y in zip(c["mjet"], c["mcol"], c["particle_mass"],
                                           c["particle_mass_collected"])]
ins = [m + p for m, p in zip(c["mins"], c["mpi"])]
bal = max(abs(a - b) / b for a, b in zip(tot, ins))
cnt = max(abs(a + b - p) for a, b, p in zip(c["particles"], c["particles_collected"], c["npi"]))
print("remesh: %d remeshes, mass balance %.2e, count balance %.2e of %g particles"
      % (c["nref"][-1], bal, cnt, c["npi"][-1]))
t.check(c["nref"][-1] > 0, "the remesher ran")
# measured: 4.9e-16 and 0 (5.3e-15 while the remesher spread particles)
t.check(bal < 5e-15, "jet + collected - inserted mass: %.2e" % bal)
t.check(cnt == 0, "particle count balance: %.2e" % cnt)

# restart halfway: the same bytes
half = os.path.join(work, "half")
code, _, err = run(BASE + ["--set", "remesh.plugin=akima", "--set", "remesh.threshold=0.03",
                           "--set", "run.output_dir=" + half, "--set", "run.final_time=%g" % (T / 2),
                           "--set", "output.checkpoint.every=%g" % (T / 2)])
t.check(code == 0, "half: %s" % err[-400:])
code, _, err = run(["--restart", os.path.join(half, "checkpoint.jsck"), "--set", "run.final_time=%g" % T])
t.check(code == 0, "restart: %s" % err[-400:])
t.check(open(os.path.join(out, "statout.dat"), "rb").read() ==
        open(os.path.join(half, "statout.dat"), "rb").read(), "restart: statout.dat identical")

# legacy
dat = os.path.join(work, "input.dat")
src = open(os.path.join(SRC, "examples", "input-3", "input.dat")).read()
src = src.replace(" Finish", " variable mass yes\n variable mass npdist 0.5d0\n"
                  " variable mass npradius 1.d-4\n variable mass npmass 5.d0\n Finish")
open(dat, "w").write(src)
code, ini, err = run(["--convert", dat])
t.check(code == 0 and "[force.particles]" in ini and "spacing = 0.5" in ini
        and ("radius = 1e-4" in ini or "radius = 1.d-4" in ini),
        "variable mass converts: %s" % (err[-300:] or ini[-300:]))
t.finish()
