"""Options that had no test, each checked on a number:
- force.viscoelastic.yield_stress: case 1 (one element, 1-D) with Y = 5000
  g cm^-1 s^-2 (0.5 in units of G) against the ODE dL/dt = W,
  dsigma/dt = Y + W/L - sigma, dW/dt = V + Q/L^2 - Fve sigma/L integrated
  here by RK4 at two step sizes;
- field.type = 2: case 1 under the RC-filtered square wave against the same ODE
  with V s(t);
- nozzle.drag_velocity = no: every released bead leaves with v_s, so the
  mean release speed vn is v_s to the printed digits; with yes it is not."""
import os
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
d = tmpdir("options")

# ---- yield stress: case 1 to 0.01 s (1 time unit), RK4 -------------------
Q, V, FVE, Y = 12.0, 2.000000121, 12.0, 0.5


def rhs(y):
    L, s, W = y
    return [W, Y + W / L - s, V + Q / (L * L) - FVE * s / L]


def rk4(h, n):
    y = [1.0, 0.0, 0.0]
    for _ in range(n):
        k1 = rhs(y)
        k2 = rhs([a + 0.5 * h * b for a, b in zip(y, k1)])
        k3 = rhs([a + 0.5 * h * b for a, b in zip(y, k2)])
        k4 = rhs([a + h * b for a, b in zip(y, k3)])
        y = [a + h / 6 * (b + 2 * c + 2 * e + f) for a, b, c, e, f in zip(y, k1, k2, k3, k4)]
    return y


ref, ref2 = rk4(1e-3, 1000), rk4(5e-4, 2000)
# the reference's own error (two step sizes): about 1e-13 relative
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                     "--set", "force.viscoelastic.yield_stress=5000", "--set", "integrator.plugin=rk4",
                     "--set", "run.final_time=0.01", "--set", "run.print_time=0.01",
                     "--set", "run.output_dir=" + os.path.join(d, "yield")])
if t.check(code == 0, "case 1 with a yield stress: %s" % err):
    h, rows = read_table(os.path.join(d, "yield", "statout.dat"))
    last = rows[-1]
    xs, sts = last[h.index("xs")], last[h.index("sts")]
    ex, es = abs(xs / ref[0] - 1), abs(sts / ref[1] - 1)
    print("yield stress: xs %.12g (ODE %.12g, rel %.1e), sts %.12g (ODE %.12g, rel %.1e); ODE "
          "self-check %.1e" % (xs, ref[0], ex, sts, ref[1], es, abs(ref[0] / ref2[0] - 1)))
    # achieved (2026-12-16): xs 7.4e-11, sts 8.5e-11 relative (jetspin's RK4
    # at 1e-6 against this one at 1e-3) -> 10x
    t.check(ex < 7.4e-10 and es < 8.5e-10, "yield stress follows dsigma/dt = Y + eps - sigma")
    # without it the stress differs by far more: the test sees the key
    Y = 0.0
    free = rk4(1e-3, 1000)
    t.check(abs(free[1] - ref[1]) > 0.1, "Y = 0.5 moves the stress (%.6g against %.6g)" % (ref[1], free[1]))

# ---- field type 2 (RC-filtered square wave): case 1 with f = 50 Hz and a
# rise time of 2 ms, i.e. f = 0.5 and tau = 0.2 in units of t0 = 0.01 s, to
# t = 1: the first half period, where the shape is s = 1 - exp(-t/tau) ----
import math
TYPE2_TOL = 5.4e-10  # achieved 5.4e-11 relative in xs (2026-12-16): 10x
Y = 0.0
SHAPE = [lambda tt: 1.0 - math.exp(-tt / 0.2) if tt > 0 else 0.0]


def rhs_t(tt, y):
    L, s_, W = y
    return [W, W / L - s_, V * SHAPE[0](tt) + Q / (L * L) - FVE * s_ / L]


def rk4_t(h, n):
    y, tt = [1.0, 0.0, 0.0], 0.0
    for _ in range(n):
        k1 = rhs_t(tt, y)
        k2 = rhs_t(tt + h / 2, [a + 0.5 * h * b for a, b in zip(y, k1)])
        k3 = rhs_t(tt + h / 2, [a + 0.5 * h * b for a, b in zip(y, k2)])
        k4 = rhs_t(tt + h, [a + h * b for a, b in zip(y, k3)])
        y = [a + h / 6 * (b + 2 * c + 2 * e + f) for a, b, c, e, f in zip(y, k1, k2, k3, k4)]
        tt += h
    return y


ref = rk4_t(1e-3, 1000)
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                     "--set", "field.type=2", "--set", "field.frequency=50", "--set", "field.rise_time=2e-3",
                     "--set", "integrator.plugin=rk4",
                     "--set", "run.final_time=0.01", "--set", "run.print_time=0.01",
                     "--set", "run.output_dir=" + os.path.join(d, "type2")])
if t.check(code == 0, "case 1 with field type 2: %s" % err):
    h, rows = read_table(os.path.join(d, "type2", "statout.dat"))
    xs = rows[-1][h.index("xs")]
    ex = abs(xs / ref[0] - 1)
    print("field type 2: xs %.12g (ODE %.12g, rel %.1e)" % (xs, ref[0], ex))

    t.check(ex < TYPE2_TOL, "field type 2 follows s = 1 - exp(-t/tau) in its first half period")
    t.check(abs(xs - rk4(1e-3, 1000)[0]) > 1e-3, "type 2 moves the jet against type 0")

# ---- drag_velocity = no: released beads at v_s ----------------------------
VS = 0.282942121
for drag in ("no", "yes"):
    out = os.path.join(d, "drag-" + drag)
    code, so, err = run(["--config", os.path.join(SRC, "configs", "demo.ini"),
                         "--set", "nozzle.drag_velocity=" + drag, "--set", "run.final_time=1e-3",
                         "--set", "output.statdat.keys=t n vn", "--set", "run.output_dir=" + out])
    if not t.check(code == 0, "demo with drag_velocity = %s: %s" % (drag, err)):
        continue
    h, rows = read_table(os.path.join(out, "statout.dat"))
    vn = [r[h.index("vn")] for r in rows if r[h.index("vn")] != 0]
    t.check(len(vn) >= 5, "drag_velocity = %s: releases in most intervals (%d)" % (drag, len(vn)))
    # the first interval's mean counts the steps before the first release
    vn = vn[1:]
    if drag == "no":
        # achieved: 1.7e-13 relative (the interval mean of v_s)
        t.check(all(abs(v / VS - 1) < 1.7e-12 for v in vn), "drag_velocity = no: vn = v_s: %s" % vn[:3])
    else:
        t.check(all(v > 10 * VS for v in vn), "drag_velocity = yes: vn far above v_s: %s" % vn[:3])
t.finish()
