# Shared by the runtime figures: the runs of file `f` flagged pareto = 1, as the datablock $front
# (columns: column `xcol`, column `ycol`; comma separated), to be drawn with `smooth unique`
# (sorted by x). Filtered into a block because a NaN row would break the front into pieces.
set table $front separator comma
plot f using (column(xcol)):(column(ycol)) with table if (column("pareto") > 0)
unset table
front_style = 'with lines lc rgb "#aaaaaa" lw 7 title "Pareto front (no run both faster and more accurate)"'
