"""Shared fixtures of the Python module's tests: the CLI binary and the source tree (from ctest's
environment, else found beside this file), and CLI runs whose CSV files the module is compared with."""
import csv
import os
import pathlib
import struct
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SCARASIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("SCARASIM_BINARY", SOURCE_DIR / "build" / "scarasim"))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def binary():
    if not BINARY.exists():
        pytest.fail("the scarasim binary is not at %s (set SCARASIM_BINARY)" % BINARY)
    return BINARY


def run_cli(binary, *args, cwd=None):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=300)
    return p.returncode, p.stdout, p.stderr


def read_csv_text(path):
    """A CSV file as (header, rows of cell texts)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def cell_value(text):
    """A CSV cell as the double it denotes: the shortest round-trip form reads back exactly; empty: NaN."""
    return float("nan") if text == "" else float(text)


def bits(x):
    """The 64 bits of a double (so that -0.0 differs from 0.0 and NaN equals NaN)."""
    return struct.unpack("<q", struct.pack("<d", float(x)))[0]


def assert_table_is_csv(table, path):
    """Every column of `table` is bitwise the CLI's CSV column at `path`, header and row count too."""
    header, rows = read_csv_text(path)
    assert list(table.keys()) == header
    assert table.rows == len(rows)
    for j, name in enumerate(header):
        column = table[name]
        assert column.dtype == np.float64
        expected = np.array([cell_value(r[j]) for r in rows], dtype=np.float64)
        same = (column.view(np.int64) == expected.view(np.int64)) | (np.isnan(column) & np.isnan(expected))
        if not same.all():
            i = int(np.argmin(same))
            pytest.fail("column %s row %d: module %r, CSV %r" % (name, i + 1, column[i], rows[i][j]))
