set output 'fig3-rho-t.png'
set logscale x
set xlabel 't + 1 (taps)'
set ylabel 'rho (lowest quarter)'
set title 'Figure 3: compaction, L = @BOX@, with F1 fits'
plot @PLOT@
