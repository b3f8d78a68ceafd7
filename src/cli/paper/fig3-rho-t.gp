set output 'fig3-rho-t.png'
set logscale x
set xlabel 't + 1 (taps)'
set ylabel 'rho (lowest quarter): seed-mean windows (A1)'
set title 'Figure 3: compaction, L = @BOX@; F1 (solid), F8 (dashed), A5 rho_inf (bar)'
plot @PLOT@
