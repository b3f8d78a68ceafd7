set output 'fig9-beta.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'beta (F5)'
set title 'Figure 9: the mobility exponent, L = @BOX@'
plot 'fig9-data.csv' using 2:3:4 with yerrorbars pt 7 title 'beta', 4 with lines dt 2 title 'paper: about 4 below w_c*', 1.5 with lines dt 3 title 'paper: about 3/2 above'
