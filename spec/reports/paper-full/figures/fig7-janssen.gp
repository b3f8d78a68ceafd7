set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig7-janssen.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'R = (WL + WR) / N (A2, linear: R = 0 shows)'
set yrange [-0.005:0.15]
set title "Figure 7: the walls' share (F4, F7; Janssen, chi = 1 row: R > 0.6)"
J(x, h, chi0) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))
plot 'fig7-data.csv' using ($1==20&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 1 title 'L = 20', \
     'fig7-data.csv' using ($1==40&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 2 title 'L = 40', \
     'fig7-data.csv' using ($1==60&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 3 title 'L = 60', \
     'fig7-data.csv' using ($1==80&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 4 title 'L = 80', \
     'fig7-data.csv' using ($1==100&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 5 title 'L = 100', \
     'fig7-data.csv' using ($1==120&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 6 title 'L = 120', \
     J(x, 17.0333, 1) with lines dt 3 lc 1 title 'Janssen, chi_0 = 1', \
     [1:3] J(x, 17.0333, 732179) with lines dt 2 lc 1 title 'F4 (fitted chi_0)', \
     [1:*] 17.0333 / (2 * 204832 * x) with lines dt 4 lc 1 title 'F7: h / (2 chi_0 x)', \
     J(x, 34.8025, 1) with lines dt 3 lc 2 notitle, \
     [1:3] J(x, 34.8025, 732179) with lines dt 2 lc 2 notitle, \
     [1:*] 34.8025 / (2 * 204832 * x) with lines dt 4 lc 2 notitle, \
     J(x, 51.9351, 1) with lines dt 3 lc 3 notitle, \
     [1:3] J(x, 51.9351, 732179) with lines dt 2 lc 3 notitle, \
     [1:*] 51.9351 / (2 * 204832 * x) with lines dt 4 lc 3 notitle, \
     J(x, 69.73, 1) with lines dt 3 lc 4 notitle, \
     [1:3] J(x, 69.73, 732179) with lines dt 2 lc 4 notitle, \
     [1:*] 69.73 / (2 * 204832 * x) with lines dt 4 lc 4 notitle, \
     J(x, 86.9059, 1) with lines dt 3 lc 5 notitle, \
     [1:3] J(x, 86.9059, 732179) with lines dt 2 lc 5 notitle, \
     [1:*] 86.9059 / (2 * 204832 * x) with lines dt 4 lc 5 notitle, \
     J(x, 103.853, 1) with lines dt 3 lc 6 notitle, \
     [1:3] J(x, 103.853, 732179) with lines dt 2 lc 6 notitle, \
     [1:*] 103.853 / (2 * 204832 * x) with lines dt 4 lc 6 notitle
