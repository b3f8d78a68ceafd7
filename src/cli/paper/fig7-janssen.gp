set output 'fig7-janssen.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'R = (WL + WR) / N (A2, linear: R = 0 shows)'
set yrange [-0.005:0.15]
set title "Figure 7: the walls' share (F4, F7; Janssen, chi = 1 row: R > 0.6)"
J(x, h, chi0) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))
plot @PLOT@
