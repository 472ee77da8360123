"""The LAMMPS -> pdmls-fit example (tools/examples/peri_bar.py), run for real.

- LAMMPS pair_style peri/pmb relaxes a bar to the uniform strain imposed by its grips, and
  pdmls-fit reconstructs it: the script's own check (displacement within 1e-8 of the grip
  displacement, derivatives within 1e-7 of eps at the last step; the step-50 transient far
  from it; tolerances justified in the script's docstring) must pass;
- the real dump (MPI-ordered atoms, LAMMPS number format) and the same data converted to CSV
  here give pdmls-fit results that agree bit for bit.
Skipped only if `lmp` is not installed (Debian package lammps, installed by `make deps`).
"""
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

from conftest import BIN, ROOT, Table, assert_provenance, run

pytestmark = pytest.mark.skipif(shutil.which("lmp") is None, reason="LAMMPS (lmp) is not installed: make deps")

SCRIPT = ROOT / "tools" / "examples" / "peri_bar.py"


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    out = tmp_path_factory.mktemp("peri_bar")
    proc = subprocess.run(["/usr/bin/python3", str(SCRIPT), "--out", str(out), "--pdmls-fit", str(BIN / "pdmls-fit")],
                          capture_output=True, text=True, timeout=600)
    return out, proc


def read_dump(path):
    """Every frame of a dump as {timestep: array sorted by id}, parsed independently of pdmls."""
    lines = pathlib.Path(path).read_text().splitlines()
    frames, i = {}, 0
    while i < len(lines):
        assert lines[i] == "ITEM: TIMESTEP", lines[i]
        step, n = int(lines[i + 1]), int(lines[i + 3])
        columns = lines[i + 8].split()[2:]
        data = np.array([[float(v) for v in ln.split()] for ln in lines[i + 9:i + 9 + n]])
        frames[step] = (columns, data[np.argsort(data[:, 0])])
        i += 9 + n
    return frames


def test_lammps_reaches_the_imposed_uniform_strain_and_pdmls_fit_recovers_it(example):
    out, proc = example
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "FAIL" not in proc.stdout and proc.stdout.count("PASS") == 4, proc.stdout
    t = Table(out / "fit.csv")
    assert_provenance(t, "pdmls-fit")
    assert sorted({int(s) for s in t.column("timestep")}) == list(range(0, 401, 50))
    assert t.columns[:7] == ["timestep", "x", "y", "z", "ux", "uy", "uz"]


def test_the_real_dump_and_its_csv_conversion_give_the_same_fit(example, tmp_path):
    out, proc = example
    assert proc.returncode == 0, proc.stderr
    frames = read_dump(out / "bar.dump")
    columns, first = frames[0]
    _, last = frames[400]
    k = {c: columns.index(c) for c in columns}
    nodes = np.column_stack([first[:, k["x"]], first[:, k["y"]], first[:, k["z"]],
                             last[:, k["c_u[1]"]], last[:, k["c_u[2]"]], last[:, k["c_u[3]"]]])
    csv = tmp_path / "last.csv"
    with open(csv, "w") as f:
        f.write("x,y,z,ux,uy,uz\n")
        for r in nodes:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    grid = Table(out / "fit.csv").comments[0].split(" grid=")[1].split()[0].replace(";", ",")
    run("pdmls-fit", csv, "--coords", "x,y,z", "--fields", "ux,uy,uz", "--grid", grid, "--derivatives",
        "-o", tmp_path / "csv_fit.csv")
    from_dump = [r[1:] for r in Table(out / "fit.csv").rows if r[0] == "400"]
    assert from_dump == Table(tmp_path / "csv_fit.csv").rows
