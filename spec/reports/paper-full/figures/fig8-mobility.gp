set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig8-mobility.png'
set xlabel 'rho'
set ylabel 'mu'
set logscale y
set title 'Figure 8: mobility against density, L = 100, with F5 fits'
plot 'fig8-data-0.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 1 title 'w_c = 32', 'fig8-data-0.csv' using 1:4 with lines lc 1 notitle, \
     'fig8-data-1.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 2 title 'w_c = 38', 'fig8-data-1.csv' using 1:4 with lines lc 2 notitle, \
     'fig8-data-2.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 3 title 'w_c = 44', 'fig8-data-2.csv' using 1:4 with lines lc 3 notitle, \
     'fig8-data-3.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 4 title 'w_c = 50', 'fig8-data-3.csv' using 1:4 with lines lc 4 notitle, \
     'fig8-data-4.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 5 title 'w_c = 56', 'fig8-data-4.csv' using 1:4 with lines lc 5 notitle, \
     'fig8-data-5.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 6 title 'w_c = 64', 'fig8-data-5.csv' using 1:4 with lines lc 6 notitle, \
     'fig8-data-6.csv' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc 7 title 'w_c = 6400', 'fig8-data-6.csv' using 1:4 with lines lc 7 notitle
