set output 'fig7-janssen.png'
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'R = (WL + WR) / N'
set title 'Figure 7: the walls'' share (F4: Janssen, fitted on 1 <= w_c/w_c* <= 3)'
chi0 = @CHI0@
R(x, h) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))
plot @PLOT@
