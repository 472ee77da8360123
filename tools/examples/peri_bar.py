#!/usr/bin/python3
"""LAMMPS peri/pmb -> pdmls-fit, end to end: a peridynamic bar stretched uniformly.

    /usr/bin/python3 tools/examples/peri_bar.py [--out DIR] [--np N]

1. runs LAMMPS on peri_bar.in (`lmp`, or `mpirun -np N lmp` with --np N): 24 x 8 x 8 points,
   grips given the affine stretch u_x = eps (X - Xc), the interior relaxing under viscous
   damping for 400 steps; the dump DIR/bar.dump holds every 50th step (step 0: undeformed);
2. runs pdmls-fit on the dump: every timestep fitted at the reference (step 0) positions,
   displacement and its derivatives on a grid through the bar -> DIR/fit.csv;
3. checks the result against the imposed uniform strain and prints one line per timestep.

Expected result. The static solution is exactly u_x = eps (X - Xc), u_y = u_z = 0 (every free
point has a complete, point-symmetric family, so the affine field carries no force), hence
du_x/dx = eps and every other derivative 0. With the damping of peri_bar.in every mode
decays at least like (1 + w1 t) exp(-w1 t), w1 t = 36.6 after 400 steps: the dynamic
residual is below 5e-15 of the grip displacement d, and the nodal displacements are then
limited by rounding (ulp of x ~ 3e-18 m, i.e. ~3e-13 d). A quadratic MLS reproduces a
linear field exactly up to rounding amplified by its Lebesgue constant and condition number
(< 1e3 here). So at the last step we require
    max |u - u_exact| <= 1e-8 d       and     max |grad u - grad u_exact| <= 1e-7 eps,
orders of magnitude above what rounding can produce, and far below the error of any real
defect (a wrong frame, atom order or reference position gives errors ~ d). To show that the
bar reached this state through its bonds, the step-50 transient must still differ by
more than 1e-4 d.
"""
import argparse
import csv
import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]

A, NX, NY, EPS, STEPS = 1.0e-3, 24, 8, 1.0e-3, 400  # passed to peri_bar.in with -var
XC = 0.5 * NX * A                                   # centre of the first and last layers
D = 0.5 * EPS * (NX - 1) * A                        # grip displacement at the first/last layer
TOL_U, TOL_GRAD, TRANSIENT = 1e-8, 1e-7, 1e-4       # see the docstring
FIELDS = "ux=c_u[1],uy=c_u[2],uz=c_u[3]"
GRID = f"{A}:{(NX - 1) * A}:{2 * (NX - 2) + 1},{A}:{(NY - 1) * A}:{NY - 1},{A}:{(NY - 1) * A}:{NY - 1}"


def run_lammps(out, np_ranks, lmp):
    cmd = [lmp, "-in", str(HERE / "peri_bar.in"), "-log", str(out / "log.lammps"), "-screen", "none"]
    for name, value in (("out", out / "bar.dump"), ("a", A), ("nx", NX), ("ny", NY), ("eps", EPS),
                        ("steps", STEPS)):
        cmd += ["-var", name, str(value)]
    if np_ranks > 1:
        extra = ["--allow-run-as-root"] if os.geteuid() == 0 else []
        cmd = ["mpirun", *extra, "--oversubscribe", "-np", str(np_ranks), *cmd]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        log = (out / "log.lammps").read_text() if (out / "log.lammps").exists() else ""
        sys.exit(f"LAMMPS failed ({' '.join(cmd)}):\n{proc.stdout}{proc.stderr}{log[-2000:]}")
    return out / "bar.dump"


def run_fit(dump, out, exe):
    cmd = [exe, dump, "--fields", FIELDS, "--positions", "reference", "--grid", GRID, "--derivatives",
           "-o", out / "fit.csv"]
    proc = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"pdmls-fit failed (exit {proc.returncode}): {proc.stderr}")
    print(proc.stdout.strip())
    return out / "fit.csv"


def errors(path):
    """Per timestep: (max |u - u_exact| / d, max |grad u - grad u_exact| / eps, statuses)."""
    with open(path) as f:
        rows = list(csv.DictReader(ln for ln in f if not ln.startswith("#")))
    result = {}
    for step in sorted({int(r["timestep"]) for r in rows}):
        sel = [r for r in rows if int(r["timestep"]) == step]
        col = lambda name: np.array([float(r[name]) for r in sel])
        exact = {"ux": EPS * (col("x") - XC), "uy": 0.0 * col("y"), "uz": 0.0 * col("z")}
        e_u = max(np.abs(col(f) - exact[f]).max() for f in exact) / D
        e_g = max(np.abs(col(f"d{f}_d{c}") - (EPS if (f, c) == ("ux", "x") else 0.0)).max()
                  for f in exact for c in "xyz") / EPS
        result[step] = (e_u, e_g, {r["status"] for r in sel})
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "reports" / "data" / "peri_bar"), help="output folder")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks for LAMMPS (mpirun -np N lmp ...)")
    ap.add_argument("--lmp", default="lmp", help="the LAMMPS executable")
    ap.add_argument("--pdmls-fit", default=str(ROOT / "build" / "bin" / "pdmls-fit"), help="the pdmls-fit executable")
    a = ap.parse_args()
    if shutil.which(a.lmp) is None:
        sys.exit(f"'{a.lmp}' not found: install the Debian package lammps (make deps)")
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fit = run_fit(run_lammps(out, a.np, a.lmp), out, a.pdmls_fit)
    result = errors(fit)
    print(f"{'timestep':>8} {'max|u-u_exact|/d':>17} {'max|grad u-eps|/eps':>20}  status")
    for step, (e_u, e_g, status) in result.items():
        print(f"{step:>8} {e_u:>17.3e} {e_g:>20.3e}  {','.join(sorted(status))}")
    last, early = max(result), 50
    e_u, e_g, status = result[last]
    checks = [(status == {"ok"}, "every query of the last step fitted"),
              (e_u <= TOL_U, f"displacement at step {last} within {TOL_U:g} d of the uniform strain"),
              (e_g <= TOL_GRAD, f"derivatives at step {last} within {TOL_GRAD:g} eps of the uniform strain"),
              (result[early][0] > TRANSIENT, f"step {early} still a transient (> {TRANSIENT:g} d)")]
    for ok, what in checks:
        print(f"{'PASS' if ok else 'FAIL'}: {what}")
    sys.exit(0 if all(ok for ok, _ in checks) else 1)


if __name__ == "__main__":
    main()
