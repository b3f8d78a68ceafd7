set output 'fig4-rho-inf.png'
set logscale x
set xlabel 'w_c'
set ylabel 'rho_inf (F1)'
set yrange [0.7:1.1]
set title 'Figure 4: rho_inf against w_c, with F2 fits'
plot @PLOT@
