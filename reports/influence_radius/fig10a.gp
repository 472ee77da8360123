# Paper Fig. 10(a): cubic spline weight, R = 0.5 delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/influence_radius'; out='fig.png'" fig10a.gp
fit = "cubic-spline_r0.5"
heading = "Fig. 10(a): cubic spline weight, R = 0.5 delta"
load "reports/curve_fit.gp"
