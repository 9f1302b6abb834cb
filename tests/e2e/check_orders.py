"""Convergence orders on manual case 1 (to ts = 1): the step is halved five
times and the error against the exact solution measured; the fitted orders
must be Euler 1, Heun 2, RK4 4, each within 0.1. Then the embedded pairs
bs32 and dp54 at rtol = atol = 1e-5 .. 1e-9 (four decades): their global
error must be proportional to the tolerance, fitted slope within 0.2 of 1."""
import math
import os
from jstest import SRC, Tally, read_table, run, tmpdir

T_END_S = 0.01      # ts = 1
T0 = 0.01           # time unit of case 1, s
# The reference is case 1's dumbbell with the groups that the CGS inputs
# give (Q, Phi, Fve V0 and L(0) equal 12, 2.000000121, 12 and 1 to about
# 1e-10 only;
# case1-exact.txt uses the rounded numbers, which would put a 1e-10 floor
# under the errors), solved here by RK4 at two fine steps.
a0, lstep, rho, rhoq, mu, G, h_cm, pot = 0.015, 0.319, 0.818912288, 3761.26389, 100.0, 1e4, 200.0, 277.8141
V0 = (math.pi * (a0 * a0)) * lstep
m0, q0 = rho * V0, rhoq * V0
L0 = math.sqrt((q0 * q0) / ((math.pi * (a0 * a0)) * G))
Q = ((q0 * mu) ** 2) / ((L0 ** 3 * m0) * (G * G))
PHI = ((q0 * pot) * (mu * mu)) / (((h_cm * L0) * m0) * (G * G))
FV = (L0 * (mu * mu)) / (m0 * G) * (V0 / L0 ** 3)


def f(y):
    L, s, W = y
    return (W, W / L - s, PHI + Q / (L * L) - FV * s / L)


def solve(h, t_end=1.0):
    y = (lstep / L0, 0.0, 0.0)  # the initial length is 1 to 1e-10 only
    for _ in range(int(round(t_end / h))):
        k1 = f(y)
        k2 = f(tuple(a + 0.5 * h * b for a, b in zip(y, k1)))
        k3 = f(tuple(a + 0.5 * h * b for a, b in zip(y, k2)))
        k4 = f(tuple(a + h * b for a, b in zip(y, k3)))
        y = tuple(a + h / 6 * (b + 2 * (c + d) + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4))
    return y


exact = solve(2e-4)
check = solve(4e-4)
agree = max(abs(a - b) / abs(a) for a, b in zip(exact, check))
print("reference at ts = 1: xs %.16g sts %.16g vxs %.16g (h and 2h agree to %.1e)" % (exact + (agree,)))
assert agree < 1e-13

# base dimensionless steps chosen so that all six runs sit in the
# asymptotic range and above rounding
CASES = [("euler", 1, 0.004), ("heun", 2, 0.02), ("rk4", 4, 0.05)]
t = Tally()
for name, order, h0 in CASES:
    hs, errs = [], []
    for k in range(6):
        h = h0 / 2 ** k
        out = tmpdir("ord")
        run(["--config", os.path.join(SRC, "configs", "case1.ini"),
             "--set", "run.output_dir=" + out,
             "--set", "integrator.plugin=" + name,
             "--set", "run.timestep=%.17g" % (h * T0),
             "--set", "run.final_time=%.17g" % T_END_S,
             "--set", "run.print_time=%.17g" % T_END_S], check=True)
        header, rows = read_table(os.path.join(out, "statout.dat"))
        last = rows[-1]
        got = [last[header.index(k)] for k in ("xs", "sts", "vxs")]
        err = max(abs(g - e) / abs(e) for g, e in zip(got, exact))
        hs.append(h)
        errs.append(err)
    lx = [math.log(h) for h in hs]
    ly = [math.log(e) for e in errs]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
    pair = [math.log2(errs[i] / errs[i + 1]) for i in range(n - 1)]
    print("%-6s h=%s" % (name, " ".join("%.3g" % h for h in hs)))
    print("       err=%s" % " ".join("%.3e" % e for e in errs))
    print("       pairwise orders %s; fitted order %.3f (expected %d)"
          % (" ".join("%.3f" % p for p in pair), slope, order))
    t.check(abs(slope - order) <= 0.1, "%s: fitted order %.3f, expected %d +- 0.1" % (name, slope, order))
    t.check(all(abs(p - order) <= 0.1 for p in pair),
            "%s: every halving within 0.1 of order %d: %s" % (name, order, pair))

TOLS = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
for name in ("bs32", "dp54"):
    errs = []
    for tol in TOLS:
        out = tmpdir("tol")
        run(["--config", os.path.join(SRC, "configs", "case1.ini"),
             "--set", "run.output_dir=" + out,
             "--set", "integrator.plugin=" + name,
             "--set", "integrator.rtol=%g" % tol,
             "--set", "integrator.atol=%g" % tol,
             "--set", "run.final_time=%.17g" % T_END_S,
             "--set", "run.print_time=%.17g" % T_END_S], check=True)
        header, rows = read_table(os.path.join(out, "statout.dat"))
        last = rows[-1]
        got = [last[header.index(k)] for k in ("xs", "sts", "vxs")]
        errs.append(max(abs(g - e) / abs(e) for g, e in zip(got, exact)))
    lx = [math.log(x) for x in TOLS]
    ly = [math.log(e) for e in errs]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
    print("%-6s tol=%s" % (name, " ".join("%.0e" % x for x in TOLS)))
    print("       err=%s; slope of error against tolerance %.3f (expected 1)"
          % (" ".join("%.3e" % e for e in errs), slope))
    t.check(abs(slope - 1.0) <= 0.2, "%s: error against tolerance slope %.3f, expected 1 +- 0.2" % (name, slope))
t.finish()
