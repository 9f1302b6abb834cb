"""output.plot with `every`: the statistics picture draws every print row
(the rows of statout.dat), the pictures of the jet stay at `every` (issue 22:
the statistics were thinned to `every`)."""
import glob
import os
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
out = os.path.join(tmpdir("plot-stats"), "demo")
code, so, err = run(["--config", os.path.join(SRC, "configs", "demo.ini"),
                     "--set", "run.final_time=1e-3", "--set", "run.print_time=1e-4",
                     "--set", "output.statdat.keys=t n x",
                     "--set", "output.plot.keys=n x", "--set", "output.plot.every=5e-4",
                     "--set", "output.plot.width=400", "--set", "output.plot.height=300",
                     "--set", "run.output_dir=" + out])
if t.check(code == 0, "demo with output.plot every = 5e-4 s: %s" % err):
    h, rows = read_table(os.path.join(out, "statout.dat"))
    lines = open(os.path.join(out, "stats.gp")).read().split("$stats << EOD\n", 1)[1]
    data = [[float(w) for w in ln.split()] for ln in lines.split("EOD\n", 1)[0].splitlines()]
    print("statout.dat: %d rows, stats.gp: %d samples" % (len(rows), len(data)))
    t.check(len(data) == len(rows), "the statistics have every print row (%d against %d)"
            % (len(data), len(rows)))
    if len(data) == len(rows):
        # achieved: 2.2e-10 relative for x, 0 for n: the printed digits (%.10g,
        # rounding up to 5e-10, against statout's 16)
        worst = max(abs(a[2] / r[h.index("x")] - 1) if r[h.index("x")] else abs(a[2])
                    for a, r in zip(data, rows))
        t.check(all(abs(a[0] - r[h.index("t")]) <= 1e-9 * 1e-4 + 1e-10 * abs(r[h.index("t")])
                    and a[1] == r[h.index("n")] for a, r in zip(data, rows)),
                "the samples are statout's rows (t, n)")
        print("x: worst relative difference %.1e" % worst)
        t.check(worst < 5e-10, "x as statout's")
    frames = sorted(glob.glob(os.path.join(out, "jet_*.png")))
    # frames at t = 0, 5e-4 and 1e-3 s
    t.check(len(frames) == 3, "pictures of the jet at every = 5e-4 s only: %s"
            % [os.path.basename(f) for f in frames])
t.finish()
