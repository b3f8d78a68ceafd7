set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig3-rho-t.png'
set logscale x
set xlabel 't + 1 (taps)'
set ylabel 'rho (lowest quarter): seed-mean windows (A1)'
set title 'Figure 3: compaction, L = 100; F1 (solid), F8 (dashed), A5 rho_inf (bar)'
plot 'fig3-data-0.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 1 title 'w_c = 32', 'fig3-data-0.csv' using ($1+1):4 with lines lc 1 notitle, 'fig3-data-0.csv' using ($1+1):5 with lines dt 2 lc 1 notitle, \
     [5001:10001] 0.809402 with lines lw 3 lc 1 notitle, \
     'fig3-data-1.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 2 title 'w_c = 38', 'fig3-data-1.csv' using ($1+1):4 with lines lc 2 notitle, 'fig3-data-1.csv' using ($1+1):5 with lines dt 2 lc 2 notitle, \
     [5001:10001] 0.834967 with lines lw 3 lc 2 notitle, \
     'fig3-data-2.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 3 title 'w_c = 44', 'fig3-data-2.csv' using ($1+1):4 with lines lc 3 notitle, 'fig3-data-2.csv' using ($1+1):5 with lines dt 2 lc 3 notitle, \
     [5001:10001] 0.84789 with lines lw 3 lc 3 notitle, \
     'fig3-data-3.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 4 title 'w_c = 50', 'fig3-data-3.csv' using ($1+1):4 with lines lc 4 notitle, 'fig3-data-3.csv' using ($1+1):5 with lines dt 2 lc 4 notitle, \
     [5001:10001] 0.867023 with lines lw 3 lc 4 notitle, \
     'fig3-data-4.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 5 title 'w_c = 56', 'fig3-data-4.csv' using ($1+1):4 with lines lc 5 notitle, 'fig3-data-4.csv' using ($1+1):5 with lines dt 2 lc 5 notitle, \
     [5001:10001] 0.884645 with lines lw 3 lc 5 notitle, \
     'fig3-data-5.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 6 title 'w_c = 64', 'fig3-data-5.csv' using ($1+1):4 with lines lc 6 notitle, 'fig3-data-5.csv' using ($1+1):5 with lines dt 2 lc 6 notitle, \
     [5001:10001] 0.896944 with lines lw 3 lc 6 notitle, \
     'fig3-data-6.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc 7 title 'w_c = 6400', 'fig3-data-6.csv' using ($1+1):4 with lines lc 7 notitle, 'fig3-data-6.csv' using ($1+1):5 with lines dt 2 lc 7 notitle, \
     [5001:10001] 0.94574 with lines lw 3 lc 7 notitle
