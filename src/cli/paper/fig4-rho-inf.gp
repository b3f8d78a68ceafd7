set output 'fig4-rho-inf.png'
set logscale x
set xlabel 'w_c'
set ylabel 'rho_inf (A5: the plateau, or F1 where not saturated)'
set yrange [0.7:1.0]
set title 'Figure 4: rho_inf against w_c, with F2 fits (over each box''s w_c)'
plot @PLOT@
