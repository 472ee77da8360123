#!/usr/bin/env python3
"""Regenerates reports/REPORT.md from the CSVs under reports/data/ and the figures.

Each part of the project contributes one section: reports/<part>/report_section.py with a
function `section(ctx) -> str` (markdown). This script only orders and frames them, and
records the toolchain versions. Run by `make all-figures`:
    /usr/bin/python3 reports/make_report.py --out reports/REPORT.md
"""
import argparse
import csv
import datetime
import importlib.util
import io
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]
REPORTS = ROOT / "reports"
DATA = REPORTS / "data"

# Section order of the report; a part without reports/<part>/report_section.py is skipped.
ORDER = ["rod_vibration", "plate_tension", "weight_function", "influence_radius", "error_budget",
         "stability", "runtime", "bench", "compare_scipy", "pdmls_fit", "lammps_compare"]


class Context:
    """What a section needs: paths, CSV reading and number formatting."""
    root = ROOT
    data = DATA
    reports = REPORTS

    @staticmethod
    def table(path):
        """Rows of a pdmls CSV as a list of dicts (the '#' header lines skipped)."""
        text = pathlib.Path(path).read_text()
        body = "\n".join(ln for ln in text.splitlines() if not ln.startswith("#"))
        return list(csv.DictReader(io.StringIO(body)))

    @staticmethod
    def provenance(path):
        """The first '#' line of a pdmls CSV (what made it)."""
        for ln in pathlib.Path(path).read_text().splitlines():
            if ln.startswith("#"):
                return ln[1:].strip()
        return ""

    @staticmethod
    def num(value, digits=3):
        """A number in compact scientific form for tables."""
        try:
            v = float(value)
        except (TypeError, ValueError):
            return str(value)
        if v == 0.0:
            return "0"
        if 1e-3 <= abs(v) < 1e4:
            return f"{v:.{digits}g}"
        return f"{v:.{digits - 1}e}"

    @staticmethod
    def markdown_table(header, rows):
        lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
        return "\n".join(lines)

    @staticmethod
    def figure(name, caption):
        return f"![{caption}](figures/{name})\n\n*{caption}*"


def version(cmd):
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=20).stdout.strip()
        return out.splitlines()[0] if out else "not found"
    except (OSError, subprocess.TimeoutExpired):
        return "not found"


def debian_version(pkg):
    return version(["dpkg-query", "-W", "-f=${Version}", pkg])


def toolchain():
    rows = [
        ("compiler", version(["g++", "--version"])),
        ("cmake", version(["cmake", "--version"])),
        ("Eigen", debian_version("libeigen3-dev")),
        ("SUNDIALS", debian_version("libsundials-dev")),
        ("nanoflann", debian_version("libnanoflann-dev")),
        ("CLI11", debian_version("libcli11-dev")),
        ("fmt", debian_version("libfmt-dev")),
        ("Google Benchmark", debian_version("libbenchmark-dev")),
        ("LAMMPS", debian_version("lammps")),
        ("gnuplot", version(["gnuplot", "--version"])),
        ("numpy / scipy", f"{debian_version('python3-numpy')} / {debian_version('python3-scipy')}"),
        ("git revision", version(["git", "-C", str(ROOT), "describe", "--always", "--dirty"])),
    ]
    return Context.markdown_table(["component", "version"], rows)


def load_section(part):
    path = REPORTS / part / "report_section.py"
    if not path.exists():
        return None
    spec = importlib.util.spec_from_file_location(f"section_{part}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(REPORTS / "REPORT.md"))
    args = parser.parse_args()
    parts = [
        "# pdmls report",
        "",
        "Every number and figure below is rebuilt from scratch by `make all-figures` on a fresh "
        "Debian 12 machine (see the README); each section names the command that made its data. "
        f"Generated {datetime.date.today().isoformat()}.",
        "",
    ]
    for part in ORDER:
        module = load_section(part)
        if module is not None:
            parts += [module.section(Context()).rstrip(), ""]
    parts += ["## Toolchain", "", toolchain(), ""]
    text = "\n".join(parts)
    pathlib.Path(args.out).write_text(text)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
