set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig9-beta.png'
set logscale x
set xlabel 'w_c / w_c* (w_c* of the box sweep, F2)'
set ylabel 'beta (F5 = F6 A3: bootstrap median, 16-84%)'
set yrange [0:7]
set title 'Figure 9: the mobility exponent, L = 100'
plot 'fig9-data.csv' using 2:3:4:5 with yerrorbars pt 7 title 'beta', 4 with lines dt 2 title 'paper: about 4 below w_c*', 1.5 with lines dt 3 title 'paper: about 3/2 above'
