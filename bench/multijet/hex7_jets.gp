set datafile separator ','
set terminal pngcairo size 900,820
set output 'hex7_jets.png'  # in OUT, with OUT/needles.csv (y,z per needle)
set size ratio -1
set title "hex7, 1 cm (configs/multijet-hex7.ini): landings 16 cm below, t <= 16 ms\nfilled: after 12 ms; open: before (first arrival); crosses: the needles"
set xlabel 'y (cm)'; set ylabel 'z (cm)'
set cblabel 'jet'; set cbrange [0.5:7.5]; set cbtics 1
set palette maxcolors 7
set palette defined (0 'blue', 1 'red', 2 'orange', 3 'forest-green', 4 'purple', 5 'cyan', 6 'black')
set grid
plot 'deposit.csv' skip 5 using ($1 >= 0.012 ? $2 : 1/0):3:18 with points pt 7 ps 0.7 lc palette notitle,      'deposit.csv' skip 5 using ($1 < 0.012 ? $2 : 1/0):3:18 with points pt 6 ps 0.7 lc palette notitle,      'needles.csv' using 1:2 with points pt 2 ps 1.5 lw 2 lc rgb 'black' notitle
