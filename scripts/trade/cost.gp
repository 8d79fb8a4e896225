# cost.gp — chip cost against chip error for every W x ROUND (docs/trade.md). Run by
# scripts/trade/report.sh as: gnuplot -e "data='F'; out='P.png'; name='N'" cost.gp
# F columns: W, ROUND, generic cells, HX8K LUT4, PSNR chip dB, max err (1/255).
set terminal pngcairo size 800,480 font "Sans,10" noenhanced
set output out
set datafile separator "\t"
set datafile missing "-"
set title "Chip cost against chip error (scene ".name.")"
set xlabel "Yosys generic cells"
set ylabel "PSNR dB of the chip's display vs the float composite"
set grid
set key bottom right box
plot data using ($2 == 1 ? $3 : 1/0):5 with points pt 7 ps 1.5 title "ROUND=1", \
     data using ($2 == 0 ? $3 : 1/0):5 with points pt 5 ps 1.5 title "ROUND=0", \
     data using 3:5:(sprintf("W=%d R=%d", $1, $2)) with labels offset 1,0.6 left font ",8" notitle
