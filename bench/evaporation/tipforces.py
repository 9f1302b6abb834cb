#!/usr/bin/env python3
"""bench/evaporation/tipforces.py TRAJ.extxyz [POTENTIAL_statV GAP_cm CP0
RHO_g/cm3]: per frame of an extxyz trajectory (CGS columns), the
accelerations of the leading bead (the tip) in cm s^-2: Coulomb from every
other bead (q_i q_j r / |r|^3, no softening: the manual's profile), its part
normal to the tip element, the applied field's q V/h, and the elastic pull
of the tip element sigma V / l (= pi a^2 sigma); their ratio; and the path
length lp (cm), the bead count, the tip's polymer fraction cp and stress.
The mass the forces see is m0 V/V0 = m0 cp0/cp (the masses column is m0,
the mass before any solvent loss). Used to explain why a drying jet coils
(bench/evaporation/README.md). Defaults: case 3 (30.02 statV over 16 cm,
0.839 g cm^-3) with cp0 0.06."""
import math
import sys


def frames(path):
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            n = int(line)
            head = f.readline()
            props = head.split("Properties=")[1].split()[0].split(":")
            cols, at = {}, 0
            for k in range(0, len(props), 3):
                w = int(props[k + 2])
                cols[props[k]] = (at, w)
                at += w
            t = float(head.split("Time=")[1].split()[0])
            rows = [f.readline().split() for _ in range(n)]
            yield t, cols, rows


def col(rows, cols, name, k=0):
    at = cols[name][0] + k
    return [float(r[at]) for r in rows]


def main():
    path = sys.argv[1]
    pot = float(sys.argv[2]) if len(sys.argv) > 2 else 30.02076857
    gap = float(sys.argv[3]) if len(sys.argv) > 3 else 16.0
    cp0 = float(sys.argv[4]) if len(sys.argv) > 4 else 0.06
    rho = float(sys.argv[5]) if len(sys.argv) > 5 else 0.839253525
    print("%8s %5s %8s %7s %6s %10s %10s %10s %10s %10s %10s %7s" %
          ("t(s)", "n", "lp(cm)", "x(cm)", "cp", "m(g)", "sigma", "aC",
           "aC_perp", "aE", "a_el", "aC/a_el"))
    for t, cols, rows in frames(path):
        if len(rows) < 3:
            continue
        x = [col(rows, cols, "pos", k) for k in range(3)]
        q = col(rows, cols, "charge")
        m = col(rows, cols, "masses")
        st = col(rows, cols, "stress")
        cp = col(rows, cols, "polymer_fraction") \
            if "polymer_fraction" in cols else [cp0] * len(rows)
        n = len(rows)
        lp = sum(math.dist((x[0][i], x[1][i], x[2][i]),
                           (x[0][i + 1], x[1][i + 1], x[2][i + 1]))
                 for i in range(n - 1))
        F = [0.0, 0.0, 0.0]
        for j in range(1, n):
            d = [x[k][0] - x[k][j] for k in range(3)]
            r = math.sqrt(sum(c * c for c in d))
            for k in range(3):
                F[k] += q[0] * q[j] * d[k] / r ** 3
        e = [x[k][1] - x[k][0] for k in range(3)]  # tip -> next bead
        le = math.sqrt(sum(c * c for c in e))
        u = [c / le for c in e]
        par = sum(F[k] * u[k] for k in range(3))
        perp = math.sqrt(max(sum(c * c for c in F) - par * par, 0.0))
        me = m[0] * cp0 / cp[0]  # the mass the forces see
        ael = st[0] * (me / rho) / le / me
        aC = math.sqrt(sum(c * c for c in F)) / me
        aE = q[0] * pot / gap / me
        print("%8.4g %5d %8.4g %7.3g %6.3g %10.3e %10.3e %10.3e %10.3e "
              "%10.3e %10.3e %7.3g" % (t, n, lp, x[0][0], cp[0], me, st[0],
                                       aC, perp / me, aE, ael,
                                       aC / ael if ael else float("inf")))


main()
