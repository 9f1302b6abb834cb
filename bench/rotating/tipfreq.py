"""How the jet's tip turns in the y-z plane, from a trajectory.

usage: tipfreq.py STATOUT TRAJ_EXTXYZ FIELD_HZ

STATOUT (statdat) and TRAJ_EXTXYZ (extxyz frames at a fixed interval) are
first checked for NaN and infinity (exit 1 if any). The tip is the leading
free bead of each frame (species C: the beads before it are frozen on the
collector); a frame pair where the tip changes (a bead lands or is removed)
is left out. Two figures:
- the turning of the tip's transverse acceleration: with u = vy + i vz,
  a = du/dt by central differences; the spectrum |sum a_k exp(-2 pi i f
  t_k)| is scanned from 1e3 Hz to the Nyquist frequency, both signs, and
  its peak refined by a parabola. A positive frequency turns from +y
  towards +z, the sense of E = (Ex, Ey cos, Ez sin) of type 3.
- the tip's angle about the x axis, atan2(z, y), unwrapped over the kept
  frame pairs: its mean rate (Hz) is how fast the tip circles the axis."""
import cmath
import math
import sys

stat, traj, f_field = sys.argv[1], sys.argv[2], float(sys.argv[3])


def finite(words):
    return all(not (math.isnan(float(w)) or math.isinf(float(w))) for w in words)


bad = sum(1 for line in open(stat) if not line.startswith("#") and not finite(line.split()))
nrows = sum(1 for line in open(stat) if not line.startswith("#"))
frames = []  # (t, index of the tip, beads in the frame, y, z, vy, vz)
with open(traj) as f:
    while True:
        head = f.readline()
        if not head:
            break
        n = int(head)
        info = f.readline()
        t = float(info.split("Time=")[1].split()[0])
        tip = None
        for i in range(n):
            w = f.readline().split()
            if not finite(w[1:]):
                bad += 1
            if tip is None and w[0] == "C":
                tip = (i, float(w[2]), float(w[3]), float(w[7]), float(w[8]))
        if tip:
            frames.append((t, tip[0], n) + tip[1:])
print("%s: %d rows; %s: %d frames from t = %.6g to %.6g s; %d numbers NaN or infinite"
      % (stat, nrows, traj, len(frames), frames[0][0], frames[-1][0], bad))
if bad:
    sys.exit(1)
dt = frames[1][0] - frames[0][0]


def same_tip(a, b):
    return a[1] == b[1] and a[2] == b[2]


acc = []
for a, b, c in zip(frames, frames[1:], frames[2:]):
    if same_tip(a, b) and same_tip(b, c):
        acc.append((b[0], (complex(c[5], c[6]) - complex(a[5], a[6])) / (2.0 * dt)))
mean = sum(v for _, v in acc) / len(acc)
acc = [(tt, v - mean) for tt, v in acc]


def power(f):
    w = -2.0 * math.pi * f
    return abs(sum(v * cmath.exp(1j * w * tt) for tt, v in acc)) / len(acc)


nyq = 0.5 / dt
span = frames[-1][0] - frames[0][0]
grid, f = [], 1e3
while f < nyq:
    grid.append(f)
    f *= 1.01
best = max((power(s * g), s * g) for g in grid for s in (1.0, -1.0))
df = 0.05 / span
fine = [best[1] + k * df for k in range(-200, 201)]
p = [power(g) for g in fine]
k = max(range(1, len(p) - 1), key=lambda i: p[i])
den = p[k - 1] - 2.0 * p[k] + p[k + 1]
peak = fine[k] + (0.5 * (p[k - 1] - p[k + 1]) / den * df if den else 0.0)
print("tip acceleration: %d frame pairs, spectrum peak at %.6g Hz (%s), field %.6g Hz, "
      "ratio %.6f (resolution 1/span = %.3g Hz); next peak below 0.8 of the field: %.3g of it"
      % (len(acc), peak, "turning from +y towards +z, the field's sense" if peak > 0
         else "turning from +y towards -z, against the field", f_field, peak / f_field,
         1.0 / span, max(power(g) for g in grid if abs(g) < 0.8 * f_field) / p[k]))
turn = 0.0
kept = 0.0
for a, b in zip(frames, frames[1:]):
    if same_tip(a, b):
        d = math.atan2(b[4], b[3]) - math.atan2(a[4], a[3])
        turn += (d + math.pi) % (2.0 * math.pi) - math.pi
        kept += b[0] - a[0]
print("tip angle about the x axis: %.3f turns in %.4g s of kept frame pairs: %.4g Hz "
      "(%s)" % (turn / (2.0 * math.pi), kept, turn / (2.0 * math.pi) / kept,
                "the field's sense" if turn > 0 else "against the field"))
