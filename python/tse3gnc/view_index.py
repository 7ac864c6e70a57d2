"""The demo's index page (results/index.html): every case's view, figures and summary in one table."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from . import view_html

__all__ = ["write_index", "FIGURES"]

#: The PNG figures a run folder holds (tse3gnc.plots.save_all), linked when present.
FIGURES = ("trajectory.png", "states.png", "estimation_errors.png", "control.png", "tracking.png")


def write_index(out: str | Path, cases: list[tuple[str, dict[str, Any]]], title: str, note: str = "") -> Path:
    """Write out/index.html for the run folders out/<case> with their summaries; return its path.

    Each case's column links its view (``view.html``), its summary (``summary.json``), its data (``run.nc``)
    and its figures, those that exist in the folder.
    """
    from .results import SUMMARY_KEYS

    out = Path(out)
    heads, links = [], []
    for name, s in cases:
        folder = out / name
        what = f"nav {s.get('nav')}, filter {s.get('filter', 'ukf')}, seed {s.get('seed')}"
        heads.append(f"<th>{html.escape(name)}<br><small>{html.escape(what)}</small></th>")
        items = [(f, f) for f in ("view.html", "summary.json", "run.nc") if (folder / f).is_file()]
        items += [(f, f[:-4]) for f in FIGURES if (folder / f).is_file()]
        cell = "<br>".join(
            f"<a href='{html.escape(name)}/{f}'>{html.escape(label)}</a>" for f, label in items
        )
        links.append(f"<td>{cell}</td>")
    rows = ["<tr><th></th>" + "".join(heads) + "</tr>", "<tr><th>files</th>" + "".join(links) + "</tr>"]
    for key in SUMMARY_KEYS:
        if key in ("scenario", "seed", "nav") or not any(key in s for _, s in cases):
            continue
        cells = "".join(f"<td>{html.escape(view_html.fmt(s.get(key)))}</td>" for _, s in cases)
        rows.append(f"<tr><th>{html.escape(key)}</th>{cells}</tr>")
    body = (
        f"<h1>{html.escape(title)}</h1>"
        + (f"<p class='note'>{html.escape(note)}</p>" if note else "")
        + f"<table class='sum' id='cases'>{''.join(rows)}</table>"
        + "".join(
            f"<p><a href='{f}'>{f}</a></p>" for f in ("summary.md", "summary.json") if (out / f).is_file()
        )
    )
    return view_html.write_page(out / "index.html", title, body, plotly=False)
