set output 'fig6-collapse.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'rho_inf (A5: the plateau, or F1 where not saturated)'
set yrange [0.7:1.0]
set title 'Figure 6: collapse of rho_inf against w_c / w_c*, with each box''s F2'
plot @PLOT@
