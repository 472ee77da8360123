# The CVODE reference programs (reference/cvode_rod, reference/cvode_fem_rod) and the reference
# data they write under reference/data/ (committed; each file's header names its command and
# tolerances). Not part of all-figures: the full FEM run takes about two minutes.
#   make reference-data   rebuild both references at the tolerances in their headers
CVODE_REF := reference/data/cvode_rod reference/data/cvode_fem_rod

.PHONY: reference-data
reference-data: build
	$(BIN)/cvode_rod --sample-every 50 --out reference/data/cvode_rod
	$(BIN)/cvode_fem_rod --sample-every 50 --out reference/data/cvode_fem_rod
