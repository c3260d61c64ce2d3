set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set colorsequence podo
set key outside right
set grid
set output 'error_vs_time_perspective.png'
set title 'Preview error against time, perspective (one point per enlargement factor)'
set xlabel 'median ms per frame'
set logscale x
set ylabel 'pixels differing by more than 2/255 (%)'
plot 'tradeoff_perspective.dat' index 1 using 3:5 with linespoints title 'exact', 'tradeoff_perspective.dat' index 2 using 3:5 with linespoints title 'oracle', 'tradeoff_perspective.dat' index 3 using 3:5 with linespoints title 'paper', 'tradeoff_perspective.dat' index 4 using 3:5 with linespoints title 'paper_guard_1', 'tradeoff_perspective.dat' index 5 using 3:5 with linespoints title 'own_entry', 'tradeoff_perspective.dat' index 6 using 3:5 with linespoints title 'guard_1', 'tradeoff_perspective.dat' index 7 using 3:5 with linespoints title 'guard_3', 'tradeoff_perspective.dat' index 8 using 3:5 with linespoints title 'edge_recheck', 'tradeoff_perspective.dat' index 9 using 3:5 with linespoints title 'block_3'
unset logscale x
set output 'psnr_vs_enlargement_perspective.png'
set title 'Preview PSNR against basic casting, perspective'
set xlabel 'enlargement factor'
set ylabel 'PSNR (dB)'
plot 'tradeoff_perspective.dat' index 3 using 1:4 with linespoints title 'paper', 'tradeoff_perspective.dat' index 4 using 1:4 with linespoints title 'paper_guard_1', 'tradeoff_perspective.dat' index 5 using 1:4 with linespoints title 'own_entry', 'tradeoff_perspective.dat' index 6 using 1:4 with linespoints title 'guard_1', 'tradeoff_perspective.dat' index 7 using 1:4 with linespoints title 'guard_3', 'tradeoff_perspective.dat' index 8 using 1:4 with linespoints title 'edge_recheck', 'tradeoff_perspective.dat' index 9 using 1:4 with linespoints title 'block_3'
set output 'ms_vs_enlargement_perspective.png'
set title 'Time per frame, perspective'
set ylabel 'median ms per frame'
set logscale y
plot 'tradeoff_perspective.dat' index 0 using 1:3 with linespoints title 'basic', 'tradeoff_perspective.dat' index 1 using 1:3 with linespoints title 'exact', 'tradeoff_perspective.dat' index 2 using 1:3 with linespoints title 'oracle', 'tradeoff_perspective.dat' index 3 using 1:3 with linespoints title 'paper', 'tradeoff_perspective.dat' index 4 using 1:3 with linespoints title 'paper_guard_1', 'tradeoff_perspective.dat' index 5 using 1:3 with linespoints title 'own_entry', 'tradeoff_perspective.dat' index 6 using 1:3 with linespoints title 'guard_1', 'tradeoff_perspective.dat' index 7 using 1:3 with linespoints title 'guard_3', 'tradeoff_perspective.dat' index 8 using 1:3 with linespoints title 'edge_recheck', 'tradeoff_perspective.dat' index 9 using 1:3 with linespoints title 'block_3'
unset logscale y
set output 'error_vs_time_parallel.png'
set title 'Preview error against time, parallel (one point per enlargement factor)'
set xlabel 'median ms per frame'
set logscale x
set ylabel 'pixels differing by more than 2/255 (%)'
plot 'tradeoff_parallel.dat' index 1 using 3:5 with linespoints title 'exact', 'tradeoff_parallel.dat' index 2 using 3:5 with linespoints title 'oracle', 'tradeoff_parallel.dat' index 3 using 3:5 with linespoints title 'paper', 'tradeoff_parallel.dat' index 4 using 3:5 with linespoints title 'paper_guard_1', 'tradeoff_parallel.dat' index 5 using 3:5 with linespoints title 'own_entry', 'tradeoff_parallel.dat' index 6 using 3:5 with linespoints title 'guard_1', 'tradeoff_parallel.dat' index 7 using 3:5 with linespoints title 'guard_3', 'tradeoff_parallel.dat' index 8 using 3:5 with linespoints title 'edge_recheck', 'tradeoff_parallel.dat' index 9 using 3:5 with linespoints title 'block_3'
unset logscale x
set output 'psnr_vs_enlargement_parallel.png'
set title 'Preview PSNR against basic casting, parallel'
set xlabel 'enlargement factor'
set ylabel 'PSNR (dB)'
plot 'tradeoff_parallel.dat' index 3 using 1:4 with linespoints title 'paper', 'tradeoff_parallel.dat' index 4 using 1:4 with linespoints title 'paper_guard_1', 'tradeoff_parallel.dat' index 5 using 1:4 with linespoints title 'own_entry', 'tradeoff_parallel.dat' index 6 using 1:4 with linespoints title 'guard_1', 'tradeoff_parallel.dat' index 7 using 1:4 with linespoints title 'guard_3', 'tradeoff_parallel.dat' index 8 using 1:4 with linespoints title 'edge_recheck', 'tradeoff_parallel.dat' index 9 using 1:4 with linespoints title 'block_3'
set output 'ms_vs_enlargement_parallel.png'
set title 'Time per frame, parallel'
set ylabel 'median ms per frame'
set logscale y
plot 'tradeoff_parallel.dat' index 0 using 1:3 with linespoints title 'basic', 'tradeoff_parallel.dat' index 1 using 1:3 with linespoints title 'exact', 'tradeoff_parallel.dat' index 2 using 1:3 with linespoints title 'oracle', 'tradeoff_parallel.dat' index 3 using 1:3 with linespoints title 'paper', 'tradeoff_parallel.dat' index 4 using 1:3 with linespoints title 'paper_guard_1', 'tradeoff_parallel.dat' index 5 using 1:3 with linespoints title 'own_entry', 'tradeoff_parallel.dat' index 6 using 1:3 with linespoints title 'guard_1', 'tradeoff_parallel.dat' index 7 using 1:3 with linespoints title 'guard_3', 'tradeoff_parallel.dat' index 8 using 1:3 with linespoints title 'edge_recheck', 'tradeoff_parallel.dat' index 9 using 1:3 with linespoints title 'block_3'
unset logscale y
set output 'step_convergence.png'
set title 'Exact mode: error against time as the step halves (reference: step/16)'
set logscale xy
set xlabel 'median ms per frame'
set ylabel 'RMSE against reference (8-bit)'
set datafile separator ','
plot 'step_convergence.csv' every ::1 using 2:3 with linespoints title 'exact', '' every ::1 using 2:3:(sprintf('%.3g mm', $1)) with labels offset 1,1 notitle
unset logscale xy
set datafile separator whitespace
