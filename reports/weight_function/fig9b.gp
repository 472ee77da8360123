# Paper Fig. 9(b): quartic spline weight (Eq. 29), R = delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/weight_function'; out='fig.png'" fig9b.gp
fit = "quartic-spline_r1"
heading = "Fig. 9(b): quartic spline weight (Eq. 29), R = delta"
load "reports/curve_fit.gp"
