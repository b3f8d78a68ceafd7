set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced
set datafile separator ','
set key outside right top box
set grid
set style data linespoints
set output 'fig10-beta-study.png'
set terminal pngcairo size 1400,560 font 'DejaVu Sans,11' noenhanced
set logscale x
set xlabel 'w_c / w_c*'
set ylabel 'beta (F6: bootstrap median, 16-84%)'
set yrange [0:8]
set style data yerrorlines
set multiplot layout 1,2 title 'Figure 10: beta by the way it is measured (spec/ANALYSIS.md F6)'
set title 'L = 60'
plot 'fig10-data.csv' using ($1==60&&strcol(3) eq 'A3'?$2*1.0000:1/0):4:5:6 with yerrorlines pt 4 lc 1 title 'A3', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 't>=10'?$2*1.0250:1/0):4:5:6 with yerrorlines pt 5 lc 2 title 't>=10', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 't>=30'?$2*1.0500:1/0):4:5:6 with yerrorlines pt 6 lc 3 title 't>=30', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 't>=100'?$2*1.0750:1/0):4:5:6 with yerrorlines pt 7 lc 4 title 't>=100', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 't>=300'?$2*1.1000:1/0):4:5:6 with yerrorlines pt 8 lc 5 title 't>=300', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 'rho-bins'?$2*1.1250:1/0):4:5:6 with yerrorlines pt 9 lc 6 title 'rho-bins', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 'raw'?$2*1.1500:1/0):4:5:6 with yerrorlines pt 10 lc 7 title 'raw', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 'mu_pile'?$2*1.1750:1/0):4:5:6 with yerrorlines pt 11 lc 8 title 'mu_pile', \
     'fig10-data.csv' using ($1==60&&strcol(3) eq 'free-rho_inf'?$2*1.2000:1/0):4:5:6 with yerrorlines pt 12 lc 9 title 'free-rho_inf', 4 with lines dt 2 lc 0 title 'paper: 4 below', 1.5 with lines dt 3 lc 0 title 'paper: 3/2 above'
set title 'L = 100'
plot 'fig10-data.csv' using ($1==100&&strcol(3) eq 'A3'?$2*1.0000:1/0):4:5:6 with yerrorlines pt 4 lc 1 title 'A3', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 't>=10'?$2*1.0250:1/0):4:5:6 with yerrorlines pt 5 lc 2 title 't>=10', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 't>=30'?$2*1.0500:1/0):4:5:6 with yerrorlines pt 6 lc 3 title 't>=30', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 't>=100'?$2*1.0750:1/0):4:5:6 with yerrorlines pt 7 lc 4 title 't>=100', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 't>=300'?$2*1.1000:1/0):4:5:6 with yerrorlines pt 8 lc 5 title 't>=300', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 'rho-bins'?$2*1.1250:1/0):4:5:6 with yerrorlines pt 9 lc 6 title 'rho-bins', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 'raw'?$2*1.1500:1/0):4:5:6 with yerrorlines pt 10 lc 7 title 'raw', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 'mu_pile'?$2*1.1750:1/0):4:5:6 with yerrorlines pt 11 lc 8 title 'mu_pile', \
     'fig10-data.csv' using ($1==100&&strcol(3) eq 'free-rho_inf'?$2*1.2000:1/0):4:5:6 with yerrorlines pt 12 lc 9 title 'free-rho_inf', 4 with lines dt 2 lc 0 notitle, 1.5 with lines dt 3 lc 0 notitle
unset multiplot
