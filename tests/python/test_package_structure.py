"""The Python package's shape: a one-way import graph, no private cross-module imports, small modules, one
SO(3) exponential, no hand-written statistics, generated stubs (test_python_floor.py checks the floor)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "python" / "tse3gnc"
MAX_LINES = 350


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
            if mod in mods and mod != "tse3gnc":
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
    big = {n: k for n, k in big.items() if k > MAX_LINES}
    assert not big, f"modules over {MAX_LINES} lines: {big}"


def test_one_so3_exponential():
    # Rodrigues' formula is written once, in C++ (tse3gnc.lie.so3_exp); Python code calls it.
    hits = [n for n, p in _modules().items() if re.search(r"\bK @ K\b", p.read_text())]
    assert not hits, f"hand-written SO(3) exponentials in {hits}"


def _code(path: Path) -> str:
    """The file's code without its docstrings and comments (what it does, not what it says)."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
                body[0] = ast.Pass()
    return ast.unparse(tree)


def test_no_hand_written_statistics_or_ellipsoid_formulas():
    code = {n: _code(p) for n, p in _modules().items()}
    # chi-square: the bound C++ functions (tse3gnc.filter.chi2_*), not scipy.stats or a series in Python
    chi2 = [n for n, c in code.items() if re.search(r"scipy\.stats|gammainc|\bchi2\.(ppf|cdf|sf)", c)]
    assert not chi2, f"hand-written or scipy chi-square code in {chi2}"
    # quantiles: np.nanquantile / np.quantile, not a hand-written interpolation between sorted values
    interp = [n for n, c in code.items() if re.search(r"np\.sort\(.*\)\[.*(floor|ceil|int\()", c)]
    assert not interp, f"hand-written quantile interpolation in {interp}"
    # the degree-2 coefficients of an ellipsoid: the C++ Degree2.from_ellipsoid
    ell = [
        n for n, c in code.items() if re.search(r"2 \* c \* c - a \* a - b \* b|a \* a - b \* b\) / \(20", c)
    ]
    assert not ell, f"hand-written ellipsoid coefficients in {ell}"


def test_no_callable_module_trick_and_no_hand_written_stubs():
    for n, p in _modules().items():
        assert "sys.modules[__name__].__class__" not in p.read_text(), n
    # the stubs are generated from the compiled module (make stubs, checked by make lint), in _core only
    hand = sorted(str(p.relative_to(PKG)) for p in PKG.rglob("*.pyi") if p.parent.name != "_core")
    assert not hand, f"hand-written stubs beside the modules: {hand}"
    generated = {p.stem for p in (PKG / "_core").glob("*.pyi")}
    assert {"__init__", "lie", "dynamics", "filter", "control", "sim", "sensors"} <= generated


def test_the_stubs_check_is_part_of_lint():
    mk = (ROOT / "Makefile").read_text()
    assert re.search(r"^lint:.*\bstubs-check\b", mk, re.M)
    assert "pybind11_stubgen" in mk


def test_all_filters_in_one_module_with_one_signature():
    import inspect

    from tse3gnc import filter as tf

    sigs = set()
    for cls in (tf.Ukf, tf.Ekf, tf.Iekf):
        params = (inspect.getdoc(cls.__init__) or "").splitlines()[0].split("(", 1)[1]
        sigs.add(tuple(re.findall(r"(\w+)(?=: )", params)))  # the parameter names, in order
    assert sigs == {("self", "model", "x0", "P0", "Q", "R", "options", "t0")}, sigs
