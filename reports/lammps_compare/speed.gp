# Cost per ordered bond (median wall time of the force evaluations, per evaluation): pdmls on 1 and
# 2 threads, LAMMPS serial and mpirun -np 2, on the default bar and on a 200 x 20 x 20 bar.
load "reports/common.gp"
set output out
f = data."/speed.csv"
set title "ns per ordered bond, same machine, same run (bench/lammps_speed.py)"
set style fill solid 0.8 border lc rgb "#444444"
set boxwidth 0.8
set logscale y
set yrange [0.2:60]
set ylabel "ns per ordered bond (wall)"
set xtics rotate by -30 nomirror
set key off
set linetype 11 lc rgb "#1b9e77"
set linetype 12 lc rgb "#d95f02"
xpos(row) = row + floor(row / 4)
plot f using (xpos($0)):"ns_per_bond":(strcol("code") eq "pdmls" ? 11 : 12): \
       xticlabels(sprintf("%s %s x%d", strcol("bar"), strcol("code"), column("workers"))) with boxes lc variable, \
     f using (xpos($0)):"ns_per_bond":(sprintf("%.2g", column("ns_per_bond"))) with labels offset 0,0.8
