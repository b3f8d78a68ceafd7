set output 'fig5-wcstar.png'
set xlabel 'L'
set ylabel 'w_c* (F2; error: A6)'
set title 'Figure 5: the critical threshold against L (F3)'
set xrange [0:@LMAX@]
set yrange [0:*]
plot 'fig5-data.csv' using 1:2:3 with yerrorbars pt 7 title 'w_c*'@FITS@, 0.43 * x with lines dt 3 title 'paper: 0.43 L'
