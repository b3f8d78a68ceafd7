set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig7-janssen.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'R = (WL + WR) / N'
set title 'Figure 7: the walls'' share (F4: Janssen, fitted on 1 <= w_c/w_c* <= 3)'
chi0 = 15557
R(x, h) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))
plot 'fig7-data.csv' using ($1==20?$2:1/0):3:4 with yerrorbars pt 7 lc 1 title 'L = 20', \
     'fig7-data.csv' using ($1==40?$2:1/0):3:4 with yerrorbars pt 7 lc 2 title 'L = 40', \
     'fig7-data.csv' using ($1==60?$2:1/0):3:4 with yerrorbars pt 7 lc 3 title 'L = 60', \
     'fig7-data.csv' using ($1==80?$2:1/0):3:4 with yerrorbars pt 7 lc 4 title 'L = 80', \
     'fig7-data.csv' using ($1==100?$2:1/0):3:4 with yerrorbars pt 7 lc 5 title 'L = 100', \
     'fig7-data.csv' using ($1==120?$2:1/0):3:4 with yerrorbars pt 7 lc 6 title 'L = 120', \
     [1:3] R(x, 20) with lines lc 1 notitle, \
     [1:3] R(x, 40) with lines lc 2 notitle, \
     [1:3] R(x, 60) with lines lc 3 notitle, \
     [1:3] R(x, 80) with lines lc 4 notitle, \
     [1:3] R(x, 100) with lines lc 5 notitle, \
     [1:3] R(x, 120) with lines lc 6 notitle
