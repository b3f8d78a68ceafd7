set output 'fig8-mobility.png'
set xlabel 'rho'
set ylabel 'mu'
set logscale y
set title 'Figure 8: mobility against density, L = @BOX@, with F5 fits'
plot @PLOT@
