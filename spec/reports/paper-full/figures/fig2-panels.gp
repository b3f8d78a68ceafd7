set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig2-panels.png'
set terminal pngcairo size 2100,760 font 'DejaVu Sans,13' noenhanced
set multiplot layout 2,6 title 'Figure 2: configurations after 10000 taps (L = 40), and their frozen grains'
unset key
unset tics
unset border
set size ratio -1
set title 'w_c = 2'
plot 'fig2-wc2.png' binary filetype=png with rgbimage
set title 'w_c = 4'
plot 'fig2-wc4.png' binary filetype=png with rgbimage
set title 'w_c = 12'
plot 'fig2-wc12.png' binary filetype=png with rgbimage
set title 'w_c = 16'
plot 'fig2-wc16.png' binary filetype=png with rgbimage
set title 'w_c = 32'
plot 'fig2-wc32.png' binary filetype=png with rgbimage
set title 'w_c = 64'
plot 'fig2-wc64.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 2'
plot 'fig2-wc2-frozen.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 4'
plot 'fig2-wc4-frozen.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 12'
plot 'fig2-wc12-frozen.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 16'
plot 'fig2-wc16-frozen.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 32'
plot 'fig2-wc32-frozen.png' binary filetype=png with rgbimage
set title 'frozen, w_c = 64'
plot 'fig2-wc64-frozen.png' binary filetype=png with rgbimage

unset multiplot
