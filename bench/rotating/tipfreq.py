"""The frequency at which the jet's tip turns in the y-z plane.

usage: tipfreq.py STATOUT FIELD_HZ [T_FROM_S]

Reads t, y, z, n of the leading bead (statdat with 17 digits, a fixed print
interval). The tip's slow drift dominates its position, so the turning is
taken from its acceleration u'' (u = y + i z, second differences), which
the rotating field drives as k (Ey cos(w t + p) + i Ez sin(w t + p)): a
positive frequency is a turn from +y towards +z (the field's sense). Rows
around a change of n (a bead removed at the collector or inserted: the
leading bead may change) are left out. The spectrum |sum a_k exp(-2 pi i f
t_k)| is scanned from 1e3 Hz to the Nyquist frequency, both signs, and its
peak refined by a parabola. Prints the peak, the field's frequency and their
ratio; also fails (exit 1) on a NaN or infinity in any row."""
import cmath
import math
import sys

path, f_field = sys.argv[1], float(sys.argv[2])
t_from = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
head, rows, bad = None, [], 0
for line in open(path):
    if line.startswith("#"):
        head = [w.split("[")[0] for w in line[1:].split()]
        continue
    vals = [float(v) for v in line.split()]
    if any(math.isnan(v) or math.isinf(v) for v in vals):
        bad += 1
    rows.append(dict(zip(head, vals)))
print("%d rows to t = %.6g s, %d with NaN or infinity" % (len(rows), rows[-1]["t"], bad))
if bad:
    sys.exit(1)
dt = rows[1]["t"] - rows[0]["t"]
acc = []
for a, b, c in zip(rows, rows[1:], rows[2:]):
    if b["t"] < t_from or not (a["n"] == b["n"] == c["n"]):
        continue
    u = [complex(r["y"], r["z"]) for r in (a, b, c)]
    acc.append((b["t"], (u[2] - 2.0 * u[1] + u[0]) / (dt * dt)))
mean = sum(v for _, v in acc) / len(acc)
acc = [(tt, v - mean) for tt, v in acc]


def power(f):
    w = -2.0 * math.pi * f
    return abs(sum(v * cmath.exp(1j * w * tt) for tt, v in acc)) / len(acc)


nyq = 0.5 / dt
span = rows[-1]["t"] - max(rows[0]["t"], t_from)
df = 0.25 / span  # a quarter of the resolution 1/span
grid = []
f = 1e3
while f < nyq:  # coarse logarithmic scan, then a fine one around the peak
    grid.append(f)
    f *= 1.01
best = max(((power(s * f), s * f) for f in grid for s in (1.0, -1.0)))
fine = [best[1] + k * df for k in range(-400, 401)]
p = [power(f) for f in fine]
k = max(range(1, len(p) - 1), key=lambda i: p[i])
den = p[k - 1] - 2.0 * p[k] + p[k + 1]
peak = fine[k] + (0.5 * (p[k - 1] - p[k + 1]) / den * df if den else 0.0)
print("tip acceleration spectrum: %d rows used from t = %.3g s, peak at %.6g Hz "
      "(%s, from +y towards %sz); field %.6g Hz; ratio %.6f; resolution %.3g Hz"
      % (len(acc), acc[0][0], peak, "the field's sense" if peak > 0 else "against the field",
         "+" if peak > 0 else "-", f_field, peak / f_field, 1.0 / span))
