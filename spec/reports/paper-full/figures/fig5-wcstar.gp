set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig5-wcstar.png'
set xlabel 'L'
set ylabel 'w_c* (F2; error: A6)'
set title 'Figure 5: the critical threshold against L (F3)'
set xrange [0:133]
set yrange [0:*]
plot 'fig5-data.csv' using 1:2:3 with yerrorbars pt 7 title 'w_c*', 0.433974 * x with lines title 'slope 0.434 (through 0)', 1.72934 + 0.407347 * x with lines dt 2 title 'with intercept', 0.43 * x with lines dt 3 title 'paper: 0.43 L'
