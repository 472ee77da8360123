# Shared look of every pdmls figure: loaded by each figure script.
set terminal pngcairo size 1000,620 enhanced font "DejaVu Sans,11" linewidth 1.5
set datafile separator ","
set datafile commentschars "#"
set key top right box opaque
set grid lc rgb "#dddddd"
set border lc rgb "#444444"
set style line 1 lc rgb "#000000" lw 2.0            # analytic / reference
set style line 2 lc rgb "#d95f02" lw 1.5            # LS
set style line 3 lc rgb "#1b9e77" lw 1.5            # MLS
set style line 4 lc rgb "#7570b3" lw 1.2 dt 2       # PD node
set style line 5 lc rgb "#e7298a" lw 1.5            # FEM / other
