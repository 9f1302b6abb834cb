"""Options that had no test, each checked on a number (issue 22):
- force.viscoelastic.tension_only: case 1 (one element, 1-D) under a reversed
  field (potential -277.8141 statV, V = -2), which compresses the element
  (sigma < 0 from t ~ 2) to t = 3 (0.03 s), against the ODE
  dL/dt = W, dsigma/dt = W/L - sigma, dW/dt = V + Q/L^2 - Fve max(sigma, 0)/L
  integrated here by RK4;
- force.airdrag direction = original: the same case with air drag, where the
  bead moves back towards the nozzle (W < 0 from t ~ 1.4): against the ODE
  with the drag -Gamma L^0.905 |W|^1.19 (original: whatever the sign of W;
  opposed: times sign(W)), Gamma read from the run's log."""
import os
import re
import sys
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
d = tmpdir("tension_drag")
WHICH = sys.argv[1:] or ["tension", "drag"]
Q, V, FVE = 12.0, -2.000000121, 12.0
T_END = 3.0  # time units of t0 = 0.01 s


def ode(tension_only=False, gamma=0.0, original=False, h=1e-3):
    def rhs(y):
        L, s, W = y
        se = max(s, 0.0) if tension_only else s
        a = V + Q / (L * L) - FVE * se / L
        if gamma:
            f = gamma * L ** 0.905 * abs(W) ** 1.19
            a -= f if original else (f if W > 0 else -f)
        return [W, W / L - s, a]

    y, smin, wmin = [1.0, 0.0, 0.0], 0.0, 0.0
    for _ in range(int(round(T_END / h))):
        k1 = rhs(y)
        k2 = rhs([a + 0.5 * h * b for a, b in zip(y, k1)])
        k3 = rhs([a + 0.5 * h * b for a, b in zip(y, k2)])
        k4 = rhs([a + h * b for a, b in zip(y, k3)])
        y = [a + h / 6 * (b + 2 * c + 2 * e + f) for a, b, c, e, f in zip(y, k1, k2, k3, k4)]
        smin, wmin = min(smin, y[1]), min(wmin, y[2])
    return y, smin, wmin


def case1(name, *sets):
    out = os.path.join(d, name)
    args = ["--config", os.path.join(SRC, "configs", "case1.ini"),
            "--set", "field.potential=-277.8141", "--set", "integrator.plugin=rk4",
            "--set", "run.timestep=1e-7",
            "--set", "run.final_time=0.03", "--set", "run.print_time=0.03",
            "--set", "run.output_dir=" + out]
    for s in sets:
        args += ["--set", s]
    code, so, err = run(args)
    if not t.check(code == 0, "case 1 (%s): %s" % (name, err)):
        return None, so + err
    h, rows = read_table(os.path.join(out, "statout.dat"))
    return rows[-1][h.index("xs")], so + err


if "tension" in WHICH:
    # ---- tension_only ----
    # the kink of max(sigma, 0) takes RK4 down to first order where sigma crosses
    # 0: a step of 2.5e-5 (self-check against 5e-5: 3e-11 relative)
    ref, smin, _ = ode(tension_only=True, h=2.5e-5)
    full, smin_full, _ = ode()
    ref2 = ode(tension_only=True, h=5e-5)[0]
    # the test sees the key: the element is compressed, and cutting the
    # compression moves the length by 5 %
    t.check(smin_full < -0.05, "the reversed field compresses the element (min sigma %.3g)" % smin_full)
    t.check(abs(ref[0] / full[0] - 1) > 0.01, "tension_only moves L (%.6g against %.6g)" % (ref[0], full[0]))
    xs, _ = case1("tension", "force.viscoelastic.tension_only=yes")
    if xs is not None:
        ex = abs(xs / ref[0] - 1)
        print("tension_only: xs %.12g (ODE %.12g, rel %.1e; ODE self-check %.1e; without the "
              "option %.12g)" % (xs, ref[0], ex, abs(ref[0] / ref2[0] - 1), full[0]))
        # achieved (2026-12-16): 9.3e-11 relative (jetspin's RK4 at 1e-5 against
        # this one at 2.5e-5, both first order at the kink) -> 10x
        t.check(ex < 9.3e-10, "tension_only: sigma < 0 transmits no force")

if "drag" in WHICH:
    # ---- airdrag direction = original ----
    AIR = ["air.density=0.00121", "air.viscosity=0.1511", "force.airdrag.plugin=airdrag"]
    for direction in ("original", "opposed"):
        xs, log = case1("drag-" + direction, "force.airdrag.direction=" + direction, *AIR)
        if xs is None:
            continue
        m = re.search(r"Gamma\s*=?\s*([0-9.eE+-]+)", log)
        if not t.check(m is not None, "the log reports Gamma"):
            continue
        gam = float(m.group(1))
        ref, _, wmin = ode(gamma=gam, original=(direction == "original"))
        other = ode(gamma=gam, original=(direction != "original"))[0]
        ex = abs(xs / ref[0] - 1)
        print("airdrag %s: Gamma %.9g, xs %.12g (ODE %.12g, rel %.1e; other direction %.12g; "
              "min W %.3g)" % (direction, gam, xs, ref[0], ex, other[0], wmin))
        t.check(wmin < -0.05, "the bead moves back towards the nozzle (min W %.3g)" % wmin)
        t.check(abs(other[0] / ref[0] - 1) > 1e-3, "the direction moves L (%.6g against %.6g)"
                % (ref[0], other[0]))
        # achieved (2026-12-16): 6.3e-11 (original), 5.7e-11 (opposed) relative,
        # Gamma printed to 9 digits moves L by ~1e-12 -> 10x the larger
        t.check(ex < 6.3e-10, "airdrag direction = %s follows its ODE" % direction)
t.finish()
