set output 'fig7-janssen.png'
set logscale xy
set xlabel 'w_c / w_c*'
set ylabel 'R = (WL + WR) / N'
set yrange [1e-4:2]
set title 'Figure 7: the walls'' share against Janssen (F4, F7; R = 0 not shown)'
J(x, h, chi0) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))
plot @PLOT@
