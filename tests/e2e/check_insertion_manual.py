"""nozzle.insertion = manual, checked on a number (issue 22): case 1 (one
element, 1-D, l_step = L0 = 1) with insertion on. Under the manual's rule a
bead is inserted (and released at once) after the first step that takes the
leading bead to 2 l_step; under `original` the held bead appears (and `n`
counts it) at 1.5 l_step. The step of the insertion follows from the case-1
ODE dL/dt = W, dsigma/dt = W/L - sigma, dW/dt = V + Q/L^2 - Fve sigma/L
(RK4 here, the crossing of L = 2 located by bisection): the first statout row
with n = 2 must be the first row at or after that step."""
import math
import os
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
d = tmpdir("insertion_manual")
Q, V, FVE = 12.0, 2.000000121, 12.0
H = 1e-6      # jetspin's step in time units (1e-8 s)
EVERY = 10    # steps per printed row (1e-7 s)


def rhs(y):
    L, s, W = y
    return [W, W / L - s, V + Q / (L * L) - FVE * s / L]


def rk4(y, h):
    k1 = rhs(y)
    k2 = rhs([a + 0.5 * h * b for a, b in zip(y, k1)])
    k3 = rhs([a + 0.5 * h * b for a, b in zip(y, k2)])
    k4 = rhs([a + h * b for a, b in zip(y, k3)])
    return [a + h / 6 * (b + 2 * c + 2 * e + f) for a, b, c, e, f in zip(y, k1, k2, k3, k4)]


def crossing(lx, h=1e-3):
    """The time at which L reaches lx."""
    y, tt = [1.0, 0.0, 0.0], 0.0
    while True:
        y2 = rk4(y, h)
        if y2[0] >= lx:
            break
        y, tt = y2, tt + h
    lo, hi = 0.0, h
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if rk4(y, mid)[0] >= lx:
            hi = mid
        else:
            lo = mid
    return tt + hi


def expected_row(lx):
    t1 = crossing(lx)
    k = math.ceil(t1 / H)  # the first step that ends with L >= lx
    # the crossing must not sit on a step boundary (it is 0.15 step inside)
    frac = t1 / H - math.floor(t1 / H)
    return t1, k, frac, EVERY * math.ceil(k / EVERY)


t1, k, frac, row = expected_row(2.0)
t15, _, _, row15 = expected_row(1.5)
# the ODE's crossing time against a 2x finer reference step: 1.1e-6 step
self_check = abs(crossing(2.0, 5e-4) - t1) / H
print("L = 2 at t = %.12g (step %.4f, self-check %.1e step): insertion after step %d, first "
      "row with n = 2 at step %d (the original's 1.5 l_step: row %d)" % (t1, t1 / H, self_check, k,
                                                                       row, row15))
t.check(0.02 < frac < 0.98 and self_check < 0.01, "the crossing is well inside a step")
out = os.path.join(d, "manual")
code, so, err = run(["--config", os.path.join(SRC, "configs", "case1.ini"),
                     "--set", "nozzle.plugin=fixed", "--set", "nozzle.insert=yes",
                     "--set", "nozzle.insertion=manual", "--set", "integrator.plugin=rk4",
                     "--set", "run.final_time=%.10g" % ((row + 5 * EVERY) * 1e-8),
                     "--set", "run.print_time=%.10g" % (EVERY * 1e-8),
                     "--set", "output.statdat.keys=ts n xs",
                     "--set", "run.output_dir=" + out])
if t.check(code == 0, "case 1 with manual insertion: %s" % err):
    h, rows = read_table(os.path.join(out, "statout.dat"))
    first = next((r for r in rows if r[h.index("n")] == 2), None)
    if t.check(first is not None, "a bead is inserted"):
        got = int(first[h.index("step")])
        prev = [r for r in rows if r[h.index("step")] < got][-1]
        print("first row with n = 2: step %d (expected %d), xs %.12g there, %.12g a row before"
              % (got, row, first[h.index("xs")], prev[h.index("xs")]))
        # achieved (2026-12-16): the same row, i.e. the insertion within the
        # 10 steps of a row (1e-5 time units) of the ODE's crossing + 1 step;
        # the tolerance is that row, exactly
        t.check(got == row, "manual insertion: the first bead at 2 l_step, not held at 1.5")
        t.check(prev[h.index("xs")] < 2.0, "the row before: L < 2 l_step (%.12g)" % prev[h.index("xs")])
t.finish()
