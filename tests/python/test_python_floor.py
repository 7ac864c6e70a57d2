"""The Python floor pyproject.toml declares is the one the code needs: 3.11 (tomllib in the scenario loader,
zarr 3 for the campaign store), and the suite runs on it."""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_declared_floor_is_what_the_code_needs():
    text = (ROOT / "pyproject.toml").read_text()
    floor = re.search(r'requires-python\s*=\s*">=(\d+)\.(\d+)"', text)
    assert floor and (int(floor[1]), int(floor[2])) == (3, 11)
    assert 'target-version = "py311"' in text and 'python_version = "3.11"' in text
    assert '"zarr>=3' in text  # zarr 3 itself requires Python >= 3.11
    assert "import tomllib" in (ROOT / "python" / "tse3gnc" / "scenario.py").read_text()
    assert sys.version_info[:2] >= (3, 11)
