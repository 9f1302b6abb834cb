#!/usr/bin/env python3
"""Steady-state means over 0.03 < t <= 0.05 s of the log table of each run,
and their relative differences from the first (reference) run."""
import os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "e2e"))
from logref import jetspin_rows

T0, T1 = 0.03, 0.05
KEYS = ["vn", "vc", "yz", "n", "angl", "lp", "rc"]


def means(path):
    rows = [r for r in jetspin_rows(path) if T0 + 1e-12 < r["t"] <= T1 + 1e-12]
    if not rows:
        sys.exit(f"{path}: no rows in {T0}..{T1} s")
    return {k: sum(r[k] for r in rows) / len(rows) for k in KEYS}, len(rows)


def wall(d):
    try:
        return open(os.path.join(d, "time.txt")).read().split()[0]
    except OSError:
        return "?"


out, ref, *others = sys.argv[1:]
m0, n0 = means(os.path.join(out, ref, "log.txt"))
print(f"steady-state means over {T0}..{T1} s ({n0} print times), relative to {ref}")
print(f"{'run':12s} {'wall s':>8s} " + " ".join(f"{k:>11s}" for k in KEYS) + "   max|rel|")
print(f"{ref:12s} {wall(os.path.join(out, ref)):>8s} " + " ".join(f"{m0[k]:11.6g}" for k in KEYS))
worst_all = 0.0
for o in others:
    m, _ = means(os.path.join(out, o, "log.txt"))
    rel = {k: (m[k] - m0[k]) / m0[k] for k in KEYS}
    worst = max(abs(v) for v in rel.values())
    worst_all = max(worst_all, worst)
    print(f"{o:12s} {wall(os.path.join(out, o)):>8s} " + " ".join(f"{rel[k]:+11.2e}" for k in KEYS) + f"   {worst:.2e}")
sys.exit(0 if worst_all <= 1e-3 else 1)
