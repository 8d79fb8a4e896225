# plots.gp — the trade study's plots for one scene (docs/trade.md). Run by
# scripts/trade/report.sh as: gnuplot -e "dir='D'; out='P'; name='N'" plots.gp
# D holds the TSV tables of `semiframe trade` (renderer.tsv, chip.tsv, blocks.tsv) and
# the Pareto fronts and per-ROUND chip rows report.sh computed (front_psnr.tsv,
# front_max.tsv, chip_r0.tsv, chip_r1.tsv); P is the prefix of
# the PNGs written (P-pareto.png, P-chip.png, P-blocks.png).

set terminal pngcairo size 1100,480 font "Sans,10" noenhanced
set datafile separator "\t"
set key top left box opaque
set grid

# --- renderer knobs: time against error, Pareto front ------------------------------
# Only the changed knobs are labelled (column 3 = 1 marks the scene's own setting, which
# would pile up on the default point); the default point gets one label of its own.
lab(c) = (column(3) == 1 ? (strcol(1) eq "default" ? "scene default" : "") : sprintf("%s=%s", strcol(1), strcol(2)))
set output out."-pareto.png"
set multiplot layout 1,2 title "Renderer knobs, scene ".name." (one block, vs ground truth)"
set logscale x
set xlabel "CPU ms per frame (median; all threads)"
set ylabel "PSNR dB (higher is better)"
plot dir."/renderer.tsv" every ::1 using 10:5 with points pt 7 ps 1.2 title "knob settings", \
     "" every ::1 using 10:5:(lab(0)) with labels offset 0.6,0.6 left font ",7" notitle, \
     dir."/front_psnr.tsv" using 1:2 with lines lw 2 lc rgb "#d62728" title "Pareto front"
set ylabel "max error, 8-bit display LSB (lower is better)"
set logscale y
plot dir."/renderer.tsv" every ::1 using 10:6 with points pt 7 ps 1.2 title "knob settings", \
     "" every ::1 using 10:6:(lab(0)) with labels offset 0.6,0.6 left font ",7" notitle, \
     dir."/front_max.tsv" using 1:2 with lines lw 2 lc rgb "#d62728" title "Pareto front"
unset multiplot
unset logscale

# --- chip: W x ROUND -----------------------------------------------------------------
set output out."-chip.png"
set multiplot layout 1,2 title "Chip lane width and rounding, scene ".name
set xlabel "lane width W (bits)"
set xtics (8, 10, 12, 16, 24)
set ylabel "PSNR dB of the chip's display vs the float composite"
plot dir."/chip_r1.tsv" using 1:3 with linespoints pt 7 lw 2 title "ROUND=1 (rounded)", \
     dir."/chip_r0.tsv" using 1:3 with linespoints pt 5 lw 2 title "ROUND=0 (truncating)"
set ylabel "max error of the chip, 8-bit display LSB (0 drawn at 1e-4)"
set logscale y
plot dir."/chip_r1.tsv" using 1:(column(4) > 0 ? column(4) : 1e-4) with linespoints pt 7 lw 2 title "ROUND=1", \
     dir."/chip_r0.tsv" using 1:(column(4) > 0 ? column(4) : 1e-4) with linespoints pt 5 lw 2 title "ROUND=0", \
     0.5 with lines dt 2 lc rgb "black" title "1/2 display LSB"
unset multiplot
unset logscale
set xtics autofreq

# --- block count ---------------------------------------------------------------------
set output out."-blocks.png"
set multiplot layout 1,2 title "Block count, scene ".name
set logscale x 2
set xlabel "blocks"
set ylabel "ms per frame (median)"
plot dir."/blocks.tsv" every ::1 using 1:4 with linespoints pt 7 lw 2 title "render, all blocks (wall)", \
     "" every ::1 using 1:14 with linespoints pt 6 lw 2 title "render, all blocks (CPU)", \
     "" every ::1 using 1:6 with linespoints pt 5 lw 2 title "C-model tree", \
     "" every ::1 using 1:5 with linespoints pt 9 lw 2 title "float tree"
set ylabel "max error of the chip tree display, W LSB"
set logscale y
set key bottom right
plot dir."/blocks.tsv" every ::1 using 1:(column(13) > 0 ? column(13) : 1/0) with linespoints pt 7 lw 2 title "vs float composite (chip only)", \
     "" every ::1 using 1:(column(11) > 0 ? column(11) : 1/0) with linespoints pt 5 lw 2 title "vs one block (+ per-block early term.)"
unset multiplot
