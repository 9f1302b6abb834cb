#!/usr/bin/env python3
"""bench/ensemble/stats.py - the figures of bench/ensemble/results.txt from a
sweep's summary.csv and ensemble.csv (written by jetspin).

  stats.py case4 SWEEP_DIR LOG   ensemble means and standard errors against
                                 the shipped log's means (one run, 0.03..0.5
                                 s, batch-means error of 8 batches of its
                                 rows, as bench/case4/stats.py), z with the
                                 ensemble's error
  stats.py chaos SWEEP_DIR       the spread of each key's window mean across
                                 the realizations; the keys whose
                                 realizations all lie within 1 % of the
                                 ensemble mean"""
import csv
import math
import os
import statistics as st
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "e2e"))
from logref import log_rows  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


what, sweep = sys.argv[1], sys.argv[2]
ens = rows(os.path.join(sweep, "ensemble.csv"))[0]
summ = [r for r in rows(os.path.join(sweep, "summary.csv")) if r["status"] == "ok"]
keys = [k[:-5] for k in ens if k.endswith("_mean")]
K = int(ens["realizations"])
w = "%s..%s s" % (ens["window_start_s"], ens["window_end_s"])
if what == "case4":
    T0 = 0.03
    ref = [r for r in log_rows(sys.argv[3]) if T0 + 1e-12 < r["t"] <= 0.5 + 1e-9]
    print("case 4: %d seeds (%s), means over %s (ensemble.csv); log 1.20: one run, %g..0.5 s (%d rows)"
          % (K, " ".join(r["seed"] for r in summ), w, T0, len(ref)))
    print("%-4s %12s %9s %9s %12s %9s %9s %7s %7s" % ("key", "ensemble", "se", "batch_se", "log 1.20", "se",
                                                      "rel diff", "z", "z_run"))
    for k in ("n", "yz", "angl", "lp", "rc", "vc", "vn"):
        m, se, bse = (float(ens[k + s]) for s in ("_mean", "_se", "_batch_se"))
        lv = [r[k] for r in ref]
        nb, L = 8, len(lv) // 8
        bm = [st.mean(lv[i * L:(i + 1) * L]) for i in range(nb)]
        lm, lse = st.mean(lv), st.stdev(bm) / math.sqrt(nb)
        z = (m - lm) / math.hypot(se, lse)
        zr = (m - lm) / math.hypot(bse, lse)  # with the runs' own errors
        print("%-4s %12.6g %9.2e %9.2e %12.6g %9.2e %+9.2e %+7.2f %+7.2f"
              % (k, m, se / abs(m), bse / abs(m), lm, lse / abs(lm), (m - lm) / lm, z, zr))
    print("(se, batch_se, log se: relative; z = (ensemble - log) / sqrt(se^2 + se_log^2), z_run the same "
          "with batch_se, the error the runs' own batch means give the ensemble mean)")
else:
    print("chaotic case: %d realizations (vary = phase), window %s" % (K, w))
    print("%-5s %12s %9s %9s %9s %9s %9s  %s" % ("key", "ensemble", "se", "sd", "max dev", "batch_se",
                                                 "sd/run se", "within 1 %"))
    indep = []
    for k in keys:
        m, se, bse = (float(ens[k + s]) for s in ("_mean", "_se", "_batch_se"))
        v = [float(r[k + "_mean"]) for r in summ]
        rse = [float(r[k + "_se"]) for r in summ]
        sd = st.stdev(v)
        dev = max(abs(x - m) for x in v) / abs(m)
        ok = dev <= 0.01
        indep += [k] if ok else []
        ratio = "%9.2f" % (sd / st.mean(rse)) if st.mean(rse) > 0 else "%9s" % "-"
        print("%-5s %12.6g %9.2e %9.2e %9.2e %9.2e %s  %s"
              % (k, m, se / abs(m), sd / abs(m), dev, bse / abs(m), ratio, "yes" if ok else "no"))
    print("(relative to the ensemble mean: se = sd/sqrt(K); sd the spread of the realizations' window "
          "means; max dev the largest |mean_k - mean|; batch_se = sqrt(sum se_k^2)/K; sd/run se: the "
          "spread over the mean batch-means error of one run, 1 when that error is honest)")
    print("realization-independent to 1 %% (every realization's mean within 1 %% of the ensemble's): %s"
          % (" ".join(indep) or "none"))
