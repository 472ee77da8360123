# Paper Fig. 10(c): cubic spline weight, R = 1.5 delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/influence_radius'; out='fig.png'" fig10c.gp
fit = "cubic-spline_r1.5"
heading = "Fig. 10(c): cubic spline weight, R = 1.5 delta"
load "reports/curve_fit.gp"
