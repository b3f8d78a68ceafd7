set output 'fig10-beta-study.png'
set terminal pngcairo size 1400,560 font 'DejaVu Sans,11' noenhanced
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'beta (F6: bootstrap median, 16-84%)'
set yrange [0:8]
set style data yerrorlines
set multiplot layout 1,2 title 'Figure 10: beta by the way it is measured (spec/ANALYSIS.md F6)'
set title 'L = @BOX1@'
plot @PLOT1@, 4 with lines dt 2 lc 0 title 'paper: 4 below', 1.5 with lines dt 3 lc 0 title 'paper: 3/2 above'
set title 'L = @BOX2@'
plot @PLOT2@, 4 with lines dt 2 lc 0 notitle, 1.5 with lines dt 3 lc 0 notitle
unset multiplot
