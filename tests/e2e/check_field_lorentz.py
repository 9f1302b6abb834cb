"""Analytic paths of one free charged bead (issue 17): the chain of the
demo jet with one element (bead 0 free, bead 1 the nozzle), no force but
the one under test, integrated by dp54, printed with 17 digits.

- static_field type 3 (the rotating field): with k = q/m = rho_q/rho_m and
  w = 2 pi f, E = (Vx/h, (Vy/h) cos(w t + p), (Vz/h) sin(w t + p)), so
    x = x0 + vx0 t + k Ex t^2 / 2,
    y = y0 + vy0 t + (k Ey / w) ((cos p - cos(w t + p)) / w - t sin p),
    z = z0 + vz0 t + (k Ez / w) (t cos p - (sin(w t + p) - sin p) / w);
  the path agrees to 1e-8 of the displacement with rtol = 1e-8 (achieved
  9.9e-10 on the reference machine).
- lorentz: B = Bz z, a bead starting with v0 along x gyrates at
  w = q B / (m c) clockwise seen from +z (a positive charge): x = x0 + r
  sin w t, y = y0 - r (1 - cos w t), r = v0 / w, for 100 periods. With
  rtol = 1e-13 the path agrees to 1e-10 of r (achieved 9.5e-12) and the
  kinetic energy stays constant to 1e-10 (achieved 1.3e-11).
- the refusals: type 3 in the 1-D model, the transverse potentials
  without type 3, type 3 without frequency, the Lorentz force in 1-D: each
  exits 2 naming the key."""
import math
import os

from jstest import Tally, read_table, run, tmpdir

t = Tally()
RHO_Q, RHO_M, H = 44000.0, 0.839253525, 16.0
C_LIGHT = 2.99792458e10
K = RHO_Q / RHO_M  # statC g^-1: the bead's q/m

JET = """[jet]
initial_length = 0.02
points = 1
nozzle_radius = 0.005
nozzle_velocity = 0.282942121
density_mass = 0.839253525
density_charge = 44000
viscosity = 20
elastic_modulus = 50000
collector_distance = 16
"""


def run_case(name, text):
    d = tmpdir(name)
    ini = os.path.join(d, "case.ini")
    with open(ini, "w") as f:
        f.write(text + JET + "[output.statdat]\nkeys = t x y z vx vy vz\n"
                "digits = 17\n")
    rc, out, err = run(["--config", ini, "--set", "run.output_dir=" + d])
    if not t.check(rc == 0, "%s: exit %d: %s" % (name, rc, err[-800:])):
        return None
    head, rows = read_table(os.path.join(d, "statout.dat"))
    return [dict(zip(head, r)) for r in rows]


def rotating():
    vx_, vy_, vz_, f, p = 30.0, 150.0, 150.0, 2.5e4, 0.7
    rows = run_case("rotating", """[run]
model = 3d
final_time = 4e-4
timestep = 1e-8
print_time = 4e-6
[field]
potential = %g
type = 3
frequency = %g
phase = %g
potential_y = %g
potential_z = %g
[integrator]
plugin = dp54
rtol = 1e-8
atol = 1e-11
""" % (vx_, f, p, vy_, vz_))
    if not rows:
        return
    w = 2.0 * math.pi * f
    ax, ay, az = K * vx_ / H, K * vy_ / H, K * vz_ / H
    r0 = rows[0]
    keys = ("x", "y", "z", "vx", "vy", "vz")
    err = dict.fromkeys(keys, 0.0)
    span = dict.fromkeys(keys, 0.0)
    for r in rows:
        tt = r["t"]
        s, c = math.sin(w * tt + p), math.cos(w * tt + p)
        exact = {
            "x": r0["x"] + r0["vx"] * tt + 0.5 * ax * tt * tt,
            "y": r0["y"] + r0["vy"] * tt +
                 ay / w * ((math.cos(p) - c) / w - tt * math.sin(p)),
            "z": r0["z"] + r0["vz"] * tt +
                 az / w * (tt * math.cos(p) - (s - math.sin(p)) / w),
            "vx": r0["vx"] + ax * tt,
            "vy": r0["vy"] + ay / w * (s - math.sin(p)),
            "vz": r0["vz"] + az / w * (math.cos(p) - c),
        }
        for k in keys:
            err[k] = max(err[k], abs(r[k] - exact[k]))
            span[k] = max(span[k], abs(exact[k] - r0[k]))
    worst = max(err[k] / span[k] for k in keys)
    print("rotating field: %d rows to t = %g s, worst error %.3g of the "
          "displacement" % (len(rows), rows[-1]["t"], worst))
    t.check(rows[-1]["t"] > 3.99e-4, "rotating field: the run ended early")
    t.check(worst <= 1e-8, "rotating field: error %.3g > 1e-8 (%s)" %
            (worst, {k: err[k] / span[k] for k in keys}))


def gyration():
    B = 1e8  # gauss
    w = K * B / C_LIGHT
    periods = 100.0
    T = periods * 2.0 * math.pi / w
    rows = run_case("lorentz", """[run]
model = 3d
final_time = %.6g
timestep = 1e-6
print_time = %.3g
[force.lorentz]
bz = %g
[integrator]
plugin = dp54
rtol = 1e-13
atol = 1e-16
""" % (T, round(T / 2000.0, 6), B))
    if not rows:
        return
    r0 = rows[0]
    v0 = r0["vx"]
    rad = v0 / w
    ep = ek = 0.0
    for r in rows:
        tt = r["t"]
        x = r0["x"] + rad * math.sin(w * tt)
        y = r0["y"] - rad * (1.0 - math.cos(w * tt))
        ep = max(ep, math.hypot(r["x"] - x, r["y"] - y) / rad,
                 abs(r["z"]) / rad)
        ke = (r["vx"] ** 2 + r["vy"] ** 2 + r["vz"] ** 2) / v0 ** 2
        ek = max(ek, abs(ke - 1.0))
    turns = rows[-1]["t"] * w / (2.0 * math.pi)
    print("lorentz: w = %.10g rad/s, r = %.6g cm, %.1f periods, path error "
          "%.3g of r, kinetic energy constant to %.3g" %
          (w, rad, turns, ep, ek))
    t.check(turns > 99.9, "lorentz: %.2f periods, expected 100" % turns)
    # the sense: a positive charge turns clockwise seen from +z, so y
    # falls first (a wrong sign of w gives the mirrored path and fails
    # the path check too)
    first = rows[1]
    t.check(first["y"] < r0["y"] and first["vy"] < 0.0,
            "lorentz: turns the wrong way (y %.3g, vy %.3g)" %
            (first["y"] - r0["y"], first["vy"]))
    t.check(ep <= 1e-10, "lorentz: path error %.3g of r > 1e-10" % ep)
    t.check(ek <= 1e-10, "lorentz: kinetic energy drift %.3g > 1e-10" % ek)


def refusals():
    base = ("[run]\nmodel = 3d\nfinal_time = 1e-6\ntimestep = 1e-8\n"
            "[integrator]\nplugin = heun\n" + JET)
    cases = [
        ("type 3 in 1-D", "1d", "[field]\npotential = 30\ntype = 3\n"
         "frequency = 1e4\npotential_y = 10\n", "needs the 3-D model"),
        ("vector without type 3", "3d", "[field]\npotential = 30\n"
         "potential_y = 10\n", "potential_y and potential_z"),
        ("type 3 without frequency", "3d", "[field]\npotential = 30\ntype = 3\n",
         "type 3 needs frequency"),
        ("phase of type 0", "3d", "[field]\npotential = 30\nphase = 1\n",
         "phase 1 rad has no effect"),
        ("lorentz in 1-D", "1d", "[force.lorentz]\nbz = 1\n",
         "needs the 3-D model"),
    ]
    for name, model, sec, want in cases:
        d = tmpdir("refuse")
        ini = os.path.join(d, "bad.ini")
        with open(ini, "w") as f:
            f.write(base.replace("model = 3d", "model = " + model) + sec)
        rc, out, err = run(["--config", ini, "--set", "run.output_dir=" + d])
        t.check(rc == 2 and want in err,
                "%s: exit %d, expected 2 with '%s': %s" % (name, rc, want, err))


rotating()
gyration()
refusals()
t.finish()
