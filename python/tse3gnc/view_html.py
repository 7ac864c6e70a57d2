"""Self-contained HTML pages for the run view, the campaign report and the demo index.

Every page carries plotly.js inline (the copy of the installed ``plotly`` package) and a Content-Security-
Policy that allows no network access at all (``connect-src 'none'``, no remote scripts, styles, images or
fonts): a page opened offline works the same, and one that tried to load anything would be refused by the
browser (the browser test checks that nothing is even attempted).
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path
from typing import Any

__all__ = ["CSP", "write_page", "figure_div", "summary_rows", "fmt", "json_script", "typed"]

#: WebGL (regl) compiles shader code with Function(): 'unsafe-eval'; Plotly styles elements inline.
CSP = (
    "default-src 'none'; script-src 'unsafe-inline' 'unsafe-eval'; style-src 'unsafe-inline'; "
    "img-src data: blob:; font-src data:; worker-src blob:; connect-src 'none'; base-uri 'none'; "
    "form-action 'none'"
)

_STYLE = """
body { font-family: sans-serif; margin: 12px 18px; color: #222; }
h1 { font-size: 20px; margin: 4px 0; } h2 { font-size: 16px; margin: 14px 0 4px; }
p.note { font-size: 12px; color: #555; max-width: 1200px; }
table.sum { border-collapse: collapse; font-size: 12px; margin: 6px 0; }
table.sum td, table.sum th { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }
code { background: #f3f3f3; padding: 1px 3px; }
"""


def fmt(value: Any) -> str:
    """A summary value for a table cell: None as 'never', floats to 4 significant digits."""
    if value is None:
        return "never"
    if isinstance(value, float):
        return "nan" if not math.isfinite(value) else f"{value:.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {fmt(v)}" for k, v in value.items())
    return str(value)


def summary_rows(summary: dict[str, Any], keys: Any = None, per_row: int = 9) -> str:
    """An HTML table of summary values, per_row to a row (keys: tse3gnc.results.SUMMARY_KEYS by default)."""
    from .results import SUMMARY_KEYS

    keys = [k for k in (keys or SUMMARY_KEYS) if k in summary and k not in ("scenario", "seed", "nav")]
    rows = []
    for i in range(0, len(keys), per_row):
        part = keys[i : i + per_row]
        rows.append("<tr>" + "".join(f"<th>{html.escape(k)}</th>" for k in part) + "</tr>")
        rows.append("<tr>" + "".join(f"<td>{html.escape(fmt(summary[k]))}</td>" for k in part) + "</tr>")
    return f"<table class='sum'>{''.join(rows)}</table>"


def figure_div(fig: Any, div_id: str) -> str:
    """The figure as a div and the script that draws it (plotly.js itself is in the page's head)."""
    import plotly.io as pio

    return pio.to_html(
        fig,
        validate=False,
        include_plotlyjs=False,
        full_html=False,
        div_id=div_id,
        auto_play=False,
        config={"displaylogo": False, "responsive": True},
    )


def write_page(out: Path, title: str, body: str, script: str = "", plotly: bool = True) -> Path:
    """Write one HTML page: the CSP, plotly.js inline (unless plotly=False), the body and an optional
    extra script."""
    from plotly.offline import get_plotlyjs

    js = (
        f"<script>window.PlotlyConfig = {{MathJaxConfig: 'local'}};</script><script>{get_plotlyjs()}</script>"
        if plotly
        else ""
    )
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    page = (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        f"<meta http-equiv='Content-Security-Policy' content=\"{CSP}\">"
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style>"
        f"{js}</head>\n<body>{body}" + (f"<script>{script}</script>" if script else "") + "</body></html>\n"
    )
    out.write_text(page, encoding="utf-8")
    return out


def typed(x: Any) -> Any:
    """A float array as a plotly.js typed-array spec (base64 little-endian float32): what plotly.py makes of
    numpy arrays in a validated figure, for the plain-dict frames."""
    import base64

    import numpy as np

    a = np.ascontiguousarray(np.asarray(x, dtype="<f4"))
    return {"dtype": "f4", "bdata": base64.b64encode(a.tobytes()).decode("ascii")}


def json_script(name: str, obj: Any) -> str:
    """A `const name = <obj as JSON>;` line for a page script (the JSON cannot close the script tag)."""
    text = json.dumps(obj).replace("</", "<\\/")
    return f"const {name} = {text};\n"
