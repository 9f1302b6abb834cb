#!/usr/bin/env python3
"""Steady-state means of a jetspin log table against a shipped JETSPIN log.

usage: steady.py RUN_LOG REF_LOG [T0 [T1]]   (seconds; default 0.03 .. end)

Means over T0 < t <= T1 of every key both tables have (and of lp, rc of the
run alone when the reference lacks them), with the relative difference."""
import os, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "e2e"))
from logref import jetspin_rows, log_rows


run_path, ref_path = sys.argv[1:3]
t0 = float(sys.argv[3]) if len(sys.argv) > 3 else 0.03
run = jetspin_rows(run_path)
t1 = float(sys.argv[4]) if len(sys.argv) > 4 else run[-1]["t"]
ref = log_rows(ref_path)
win = lambda rows: [r for r in rows if t0 + 1e-9 < r["t"] <= t1 + 1e-9]
a, b = win(run), win(ref)
print(f"means over {t0:g} < t <= {t1:g} s: run {len(a)} rows, reference {len(b)} rows")
print(f"{'key':5s} {'jetspin':>14s} {'reference':>14s} {'rel diff':>10s}")
for k in ["n", "nref", "angl", "yz", "vc", "vn", "lp", "rc"]:
    if not a or k not in a[0]:
        continue
    ma = sum(r[k] for r in a) / len(a)
    if b and k in b[0]:
        mb = sum(r[k] for r in b) / len(b)
        print(f"{k:5s} {ma:14.6g} {mb:14.6g} {(ma - mb) / mb:+10.2e}")
    else:
        print(f"{k:5s} {ma:14.6g} {'(not in log)':>14s}")
