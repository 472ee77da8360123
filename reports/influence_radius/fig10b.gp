# Paper Fig. 10(b): cubic spline weight, R = delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/influence_radius'; out='fig.png'" fig10b.gp
fit = "cubic-spline_r1"
heading = "Fig. 10(b): cubic spline weight, R = delta"
load "reports/curve_fit.gp"
