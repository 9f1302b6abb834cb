#!/usr/bin/env python3
"""Case 4 steady state: per-seed means over T0..t_end of the run logs, their
mean and standard error over seeds, against the version-1.20 log's means over
T0..0.5 s with a batch-means standard error (8 batches of its 1e-2 s rows).
A key passes when |difference| <= 3 sqrt(se_runs^2 + se_log^2)."""
import math, os, statistics as st, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "e2e"))
from logref import jetspin_rows, log_rows

T0 = 0.03
KEYS = ["n", "yz", "angl", "lp", "rc", "vc", "vn"]


def window(rows, t1):
    return [r for r in rows if T0 + 1e-12 < r["t"] <= t1 + 1e-12]


ref_path, out, *seeds = sys.argv[1:]
ref = window(log_rows(ref_path), 0.5 + 1e-9)
per_seed, t_end = [], None
for s in seeds:
    rows = jetspin_rows(os.path.join(out, f"seed-{s}", "log.txt"))
    if not rows:
        sys.exit(f"seed {s}: no rows")
    t_end = rows[-1]["t"]
    w = window(rows, t_end)
    per_seed.append({k: st.mean(r[k] for r in w) for k in KEYS})
print(f"case 4: {len(seeds)} seeds, means over {T0}..{t_end:g} s; log: one run, {T0}..0.5 s ({len(ref)} rows)")
print(f"{'key':5s} {'jetspin':>12s} {'se':>9s} {'log 1.20':>12s} {'se':>9s} {'rel diff':>9s} {'z':>6s}")
ok = True
for k in KEYS:
    v = [p[k] for p in per_seed]
    m = st.mean(v)
    se = st.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan")
    lv = [r[k] for r in ref]
    nb = 8
    L = len(lv) // nb
    bm = [st.mean(lv[i * L:(i + 1) * L]) for i in range(nb)]
    lm, lse = st.mean(lv), st.stdev(bm) / math.sqrt(nb)
    z = (m - lm) / math.sqrt(se * se + lse * lse)
    ok &= abs(z) <= 3
    print(f"{k:5s} {m:12.6g} {se/abs(m):9.2e} {lm:12.6g} {lse/abs(lm):9.2e} {(m-lm)/lm:+9.2e} {z:+6.2f}")
print("within 3 standard errors:", "all" if ok else "NOT all")
sys.exit(0 if ok else 1)
