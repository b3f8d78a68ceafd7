set output 'fig6-collapse.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'rho_inf (F1)'
set yrange [0.7:1.1]
set title 'Figure 6: collapse of rho_inf against w_c / w_c*'
plot @PLOT@
