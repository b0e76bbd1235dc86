"""The examples (top-level examples/) run with a non-interactive backend, each writing its PNG."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = sorted((SOURCE_DIR / "examples").glob("*.py"))
PNG = b"\x89PNG\r\n\x1a\n"


def test_there_are_examples():
    names = {p.stem for p in EXAMPLES}
    assert {"fk_ik", "envelope", "jacobian_singularity", "interpolation", "free_swing"} <= names


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_writes_its_png(script, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, env=env, timeout=240)
    assert p.returncode == 0, p.stderr
    png = tmp_path / (script.stem + ".png")
    assert png.exists(), p.stdout
    data = png.read_bytes()
    assert data.startswith(PNG) and len(data) > 10_000
    assert p.stdout.strip() == str(png)
