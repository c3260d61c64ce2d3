# The report's plots, filled in by `corridor report` (app/report_writers.cpp) and run by gnuplot in the
# report folder. Placeholders: METHODS (method names in the order of the blocks of each .dat file:
# basic, exact, oracle, then the corridor variants), PROJECTIONS and TRADEOFF_DATA_FILES (one .dat
# file per projection, same order), STEP_DATA (the step-convergence CSV).
set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set colorsequence podo
set key outside right
set grid

methods = "basic exact oracle paper paper_guard_1 own_entry guard_1 guard_3 edge_recheck block_3"
projections = "perspective parallel"
tradeoff_files = "tradeoff_perspective.dat tradeoff_parallel.dat"
last = words(methods) - 1  # gnuplot's index counts blocks from 0

# Per projection: error against time (each method a curve through its enlargement points; exact and
# oracle sit at zero error), then PSNR and time against the enlargement factor.
do for [k = 1:words(projections)] {
  projection = word(projections, k)
  data = word(tradeoff_files, k)
  set output 'error_vs_time_'.projection.'.png'
  set title 'Preview error against time, '.projection.' (one point per enlargement factor)'
  set xlabel 'median ms per frame'
  set logscale x
  set ylabel 'pixels differing by more than 2/255 (%)'
  plot for [n = 1:last] data index n using 3:5 with linespoints title word(methods, n + 1)
  unset logscale x
  set output 'psnr_vs_enlargement_'.projection.'.png'
  set title 'Preview PSNR against basic casting, '.projection
  set xlabel 'enlargement factor'
  set ylabel 'PSNR (dB)'
  plot for [n = 3:last] data index n using 1:4 with linespoints title word(methods, n + 1)
  set output 'ms_vs_enlargement_'.projection.'.png'
  set title 'Time per frame, '.projection
  set ylabel 'median ms per frame'
  set logscale y
  plot for [n = 0:last] data index n using 1:3 with linespoints title word(methods, n + 1)
  unset logscale y
}

# Exact mode: discretisation error against time as the step halves.
set output 'step_convergence.png'
set title 'Exact mode: error against time as the step halves (reference: step/16)'
set logscale xy
set xlabel 'median ms per frame'
set ylabel 'RMSE against reference (8-bit)'
set datafile separator ','
plot 'step_convergence.csv' every ::1 using 2:3 with linespoints title 'exact', \
     '' every ::1 using 2:3:(sprintf('%.3g mm', $1)) with labels offset 1,1 notitle
unset logscale xy
set datafile separator whitespace
