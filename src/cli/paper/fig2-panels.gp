set output 'fig2-panels.png'
set terminal pngcairo size 2100,760 font 'DejaVu Sans,13' noenhanced
set multiplot layout 2,6 title 'Figure 2: configurations after @TAPS@ taps (L = @BOX@), and their frozen grains'
unset key
unset tics
unset border
set size ratio -1
@PANELS@
unset multiplot
