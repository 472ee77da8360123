# Paper Fig. 8(b): truncated exponential weight (Eq. 27), alpha = 0.4, R = delta: MLS fits of the Sec. 5.1 data.
# Usage: gnuplot -e "data='reports/data/weight_function'; out='fig.png'" fig8b.gp
fit = "exponential_a0.4_r1"
heading = "Fig. 8(b): truncated exponential weight (Eq. 27), alpha = 0.4, R = delta"
load "reports/curve_fit.gp"
