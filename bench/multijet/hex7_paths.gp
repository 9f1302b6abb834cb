# Side views (x down from the nozzles to the collector at 16 cm, y across)
# of hex7's seven jets in flight at three instants, from the beads that
# bench/multijet/paths.py writes (PREFIX<ms>.dat). In OUT:
#   python3 bench/multijet/paths.py OUT/traj.xyz 7 16 0.012,0.03,0.05 OUT/paths
#   cd OUT; gnuplot -e "t1=12; t2=30; t3=50" BUILD_SRC/bench/multijet/hex7_paths.gp
if (!exists("t1")) t1 = 12
if (!exists("t2")) t2 = 30
if (!exists("t3")) t3 = 50
set terminal pngcairo noenhanced size 1800,470 font ",11"
set output 'hex7_paths.png'
set multiplot layout 1,3
set xlabel 'y (cm)'
set ylabel 'x (cm): nozzles at 0, collector at 16'
set yrange [16.5:-0.5]
set xrange [-36:36]
set size ratio -1
set key top right font ",9"
do for [t in sprintf("%d %d %d", t1, t2, t3)] {
  set title sprintf('hex7 at %s ms (needles 1 cm apart; coulomb_tree, dp54)', t)
  plot for [k=0:6] sprintf('paths%s.dat', t) index k using 2:1 with lines lw 1 title sprintf('jet %d', k+1)
}
unset multiplot
