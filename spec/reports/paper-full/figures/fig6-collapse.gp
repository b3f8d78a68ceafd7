set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig6-collapse.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'rho_inf (F1)'
set yrange [0.7:1.1]
set title 'Figure 6: collapse of rho_inf against w_c / w_c*'
plot 'fig4-data.csv' using ($1==20?$5:1/0):3:4 with yerrorbars pt 7 lc 1 title 'L = 20', \
     'fig4-data.csv' using ($1==40?$5:1/0):3:4 with yerrorbars pt 7 lc 2 title 'L = 40', \
     'fig4-data.csv' using ($1==60?$5:1/0):3:4 with yerrorbars pt 7 lc 3 title 'L = 60', \
     'fig4-data.csv' using ($1==80?$5:1/0):3:4 with yerrorbars pt 7 lc 4 title 'L = 80', \
     'fig4-data.csv' using ($1==100?$5:1/0):3:4 with yerrorbars pt 7 lc 5 title 'L = 100', \
     'fig4-data.csv' using ($1==120?$5:1/0):3:4 with yerrorbars pt 7 lc 6 title 'L = 120'
