# gnuplot: error against frame time on log axes from bench/results/error_vs_time.csv,
# one curve per shading mode (1x1 supersampling, rising triangle count), 2x2 and 4x4
# as smaller points, the Pareto front circled. Run by scripts/bench.sh.
set terminal pngcairo size 1000,640 font "DejaVu Sans,11"
set output 'docs/error-vs-time.png'
set datafile separator ','
set logscale xy
set xlabel 'frame time, ms (pre-pass + trace + shade; median; 480 x 270)'
set ylabel 'RMSE against the exact spheres'
set title 'Three spheres as UV meshes of 24 to 2,000,000 triangles: error against time'
set key top right
set grid
f = 'bench/results/error_vs_time.csv'
sel(mode, ss) = (strcol(1) eq 'spheres' && strcol(3) eq mode && $4 == ss) ? $5 : 1/0
plot f using 9:(sel('flat', 1)) with linespoints lw 2 pt 7 lc rgb '#d95f02' title 'flat', \
     f using 9:(sel('gouraud', 1)) with linespoints lw 2 pt 7 lc rgb '#1b9e77' title 'Gouraud', \
     f using 9:(sel('phong', 1)) with linespoints lw 2 pt 7 lc rgb '#7570b3' title 'Phong', \
     f using 9:(sel('flat', 2)) with points pt 6 ps 0.7 lc rgb '#d95f02' notitle, \
     f using 9:(sel('gouraud', 2)) with points pt 6 ps 0.7 lc rgb '#1b9e77' notitle, \
     f using 9:(sel('phong', 2)) with points pt 6 ps 0.7 lc rgb '#7570b3' notitle, \
     f using 9:(sel('flat', 4)) with points pt 4 ps 0.7 lc rgb '#d95f02' notitle, \
     f using 9:(sel('gouraud', 4)) with points pt 4 ps 0.7 lc rgb '#1b9e77' notitle, \
     f using 9:(sel('phong', 4)) with points pt 4 ps 0.7 lc rgb '#7570b3' notitle, \
     f using 9:((strcol(1) eq 'spheres' && $14 == 1) ? $5 : 1/0) with points pt 6 ps 2.2 lw 2 lc rgb 'black' title 'Pareto front (circles 2x2, squares 4x4)'
