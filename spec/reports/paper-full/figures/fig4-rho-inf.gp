set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig4-rho-inf.png'
set logscale x
set xlabel 'w_c'
set ylabel 'rho_inf (A5: the plateau, or F1 where not saturated)'
set yrange [0.7:1.0]
set title 'Figure 4: rho_inf against w_c, with F2 fits (over each box''s w_c)'
plot 'fig4-data.csv' using ($1==20&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 1 title 'L = 20', 'fig4-fit.csv' using ($1==20?$2:1/0):3 with lines lc 1 notitle, \
     'fig4-data.csv' using ($1==40&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 2 title 'L = 40', 'fig4-fit.csv' using ($1==40?$2:1/0):3 with lines lc 2 notitle, \
     'fig4-data.csv' using ($1==60&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 3 title 'L = 60', 'fig4-fit.csv' using ($1==60?$2:1/0):3 with lines lc 3 notitle, \
     'fig4-data.csv' using ($1==80&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 4 title 'L = 80', 'fig4-fit.csv' using ($1==80?$2:1/0):3 with lines lc 4 notitle, \
     'fig4-data.csv' using ($1==100&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 5 title 'L = 100', 'fig4-fit.csv' using ($1==100?$2:1/0):3 with lines lc 5 notitle, \
     'fig4-data.csv' using ($1==120&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc 6 title 'L = 120', 'fig4-fit.csv' using ($1==120?$2:1/0):3 with lines lc 6 notitle
