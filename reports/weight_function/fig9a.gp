# Paper Fig. 9(a): cubic spline weight (Eq. 28), R = delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/weight_function'; out='fig.png'" fig9a.gp
fit = "cubic-spline_r1"
heading = "Fig. 9(a): cubic spline weight (Eq. 28), R = delta"
load "reports/curve_fit.gp"
