set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig6-collapse.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'rho_inf (A5: the plateau, or F1 where not saturated)'
set yrange [0.7:1.0]
set title 'Figure 6: collapse of rho_inf against w_c / w_c*, with each box''s F2'
plot 'fig4-data.csv' using ($1==20&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 1 title 'L = 20', 'fig4-fit.csv' using ($1==20?$4:1/0):3 with lines lc 1 notitle, \
     'fig4-data.csv' using ($1==40&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 2 title 'L = 40', 'fig4-fit.csv' using ($1==40?$4:1/0):3 with lines lc 2 notitle, \
     'fig4-data.csv' using ($1==60&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 3 title 'L = 60', 'fig4-fit.csv' using ($1==60?$4:1/0):3 with lines lc 3 notitle, \
     'fig4-data.csv' using ($1==80&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 4 title 'L = 80', 'fig4-fit.csv' using ($1==80?$4:1/0):3 with lines lc 4 notitle, \
     'fig4-data.csv' using ($1==100&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 5 title 'L = 100', 'fig4-fit.csv' using ($1==100?$4:1/0):3 with lines lc 5 notitle, \
     'fig4-data.csv' using ($1==120&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc 6 title 'L = 120', 'fig4-fit.csv' using ($1==120?$4:1/0):3 with lines lc 6 notitle
