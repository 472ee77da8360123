# Paper Fig. 8(a): truncated exponential weight (Eq. 27), alpha = 0.5, R = delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/weight_function'; out='fig.png'" fig8a.gp
fit = "exponential_a0.5_r1"
heading = "Fig. 8(a): truncated exponential weight (Eq. 27), alpha = 0.5, R = delta"
load "reports/curve_fit.gp"
