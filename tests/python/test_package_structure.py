"""The Python package's shape: a one-way import graph, no private cross-module imports, small modules, one
SO(3) exponential, and the Python floor that pyproject.toml declares (3.10, with tomli for TOML)."""

from __future__ import annotations

import ast
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "python" / "tse3gnc"
MAX_LINES = 350
# The old Monte Carlo module, being replaced by the tse3gnc.campaign package in a separate change.
LEGACY = {"tse3gnc.montecarlo"}


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(PKG).with_suffix("")
        parts = [x for x in rel.parts if x != "__init__"]
        out[".".join(["tse3gnc", *parts])] = p
    return out


def _imports(name: str, path: Path) -> list[tuple[str, list[str]]]:
    """(imported module, imported names) of every import in the file, function-level ones included."""
    pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = pkg
            for _ in range(max(node.level - 1, 0)):
                base = base.rpartition(".")[0]
            mod = (base + ("." + node.module if node.module else "")) if node.level else (node.module or "")
            found.append((mod, [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            found.extend((a.name, []) for a in node.names)
    return found


def test_import_graph_is_one_way_and_imports_nothing_private():
    mods = _modules()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        for mod, names in _imports(name, path):
            targets = [mod] if mod in mods else []
            targets += [f"{mod}.{n}" for n in names if f"{mod}.{n}" in mods]  # from . import plots
            for t in targets:
                if t != name and not name.startswith(t + "."):  # a package's own __init__ is not a cycle
                    graph[name].add(t)
            if mod in mods and mod != "tse3gnc" and name not in LEGACY:
                private = [n for n in names if n.startswith("_") and f"{mod}.{n}" not in mods]
                assert not private, f"{name} imports private {private} from {mod}"
    state: dict[str, int] = {}

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for t in graph[m]:
            assert state.get(t) != 1, "import cycle: " + " -> ".join([*stack, m, t])
            if t not in state:
                visit(t, [*stack, m])
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m, [])


def test_no_module_over_the_size_limit():
    big = {n: len(p.read_text().splitlines()) for n, p in _modules().items()}
    big = {n: k for n, k in big.items() if k > MAX_LINES and n not in LEGACY}
    assert not big, f"modules over {MAX_LINES} lines: {big}"


def test_one_so3_exponential():
    # Rodrigues' formula is written once, in C++ (tse3gnc.lie.so3_exp); Python code calls it.
    hits = [
        n
        for n, p in _modules().items()
        if re.search(r"\bK @ K\b", p.read_text())
        and n not in {"tse3gnc.dispersions", *LEGACY}  # the campaign change replaces these
    ]
    assert not hits, f"hand-written SO(3) exponentials in {hits}"


def test_declared_python_floor_is_consistent():
    text = (ROOT / "pyproject.toml").read_text()
    floor = re.search(r'requires-python\s*=\s*">=(\d+)\.(\d+)"', text)
    assert floor and (int(floor[1]), int(floor[2])) == (3, 10)
    assert 'target-version = "py310"' in text and 'python_version = "3.10"' in text
    # tomllib is 3.11+: the backport is a dependency below 3.11, and the loader falls back to it.
    assert re.search(r'"tomli>=[\d.]+; python_version < \'3\.11\'"', text)
    assert "import tomli as tomllib" in (PKG / "scenario.py").read_text()


def _python310() -> str | None:
    for cand in ("/root/.pyenv/versions/3.10.13/bin/python", "python3.10"):
        exe = cand if Path(cand).exists() else shutil.which(cand)
        if exe and subprocess.run([exe, "-c", "pass"], capture_output=True).returncode == 0:
            return exe
    return None


@pytest.mark.skipif(_python310() is None, reason="no Python 3.10 interpreter on this machine")
def test_sources_compile_and_toml_loads_on_the_floor(tmp_path: Path):
    exe = _python310()
    assert exe is not None
    files = [str(p) for p in _modules().values()]
    subprocess.run([exe, "-m", "py_compile", *files], check=True, capture_output=True)
    # The loader's TOML import, run on 3.10 (tomllib absent there), reads a built-in scenario like 3.11's.
    src = (PKG / "scenario.py").read_text()
    block = src[src.index("if sys.version_info >= (3, 11):") :].split("\n\n")[0]
    code = f"import sys, json\n{block}\nprint(json.dumps(tomllib.loads(open(sys.argv[1]).read())))"
    have_tomli = subprocess.run([exe, "-c", "import tomli"], capture_output=True).returncode == 0
    if not have_tomli:
        pytest.skip("Python 3.10 is present but tomli is not installed for it")
    toml = ROOT / "scenarios" / "bennu.toml"
    out = subprocess.run([exe, "-c", code, str(toml)], check=True, capture_output=True, text=True).stdout
    if sys.version_info >= (3, 11):
        import tomllib

        assert json.loads(out) == json.loads(json.dumps(tomllib.loads(toml.read_text())))
