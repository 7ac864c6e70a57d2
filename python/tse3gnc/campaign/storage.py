"""Campaign storage: the folder, its manifest, one atomic file per finished run, resume."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..scenario import Scenario

__all__ = ["CampaignError", "config_hash", "finished_runs", "load_run", "write_json", "write_run"]

FORMAT = 1
MANIFEST = "manifest.json"
RUNS_DIR = "runs"
_RUN_RE = re.compile(r"^run_(\d+)\.npz$")
_PARTIAL = ".partial"


class CampaignError(ValueError):
    """The campaign folder does not match this campaign (or is not a campaign folder)."""


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in sorted(x.items())}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return repr(x)  # exact, and inf/nan safe
    return x


def config_hash(scenario: Scenario) -> str:
    """sha256 of the validated SI config (canonical JSON, floats exact): equal iff the runs would be."""
    text = json.dumps(_jsonable(scenario.config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _atomic_write_bytes(path: Path, write: Callable[[Any], None]) -> None:
    tmp = path.with_name(path.name + f"{_PARTIAL}-{os.getpid()}")
    with open(tmp, "wb") as f:
        write(f)
    os.replace(tmp, path)


def write_json(path: Path, obj: Any) -> None:
    _atomic_write_bytes(path, lambda f: f.write((json.dumps(obj, indent=2) + "\n").encode()))


def write_run(folder: Path, index: int, arrays: dict[str, np.ndarray]) -> Path:
    path = folder / RUNS_DIR / f"run_{index:06d}.npz"
    _atomic_write_bytes(path, lambda f: np.savez(f, **arrays))  # type: ignore[arg-type]
    return path


def finished_runs(out: str | Path) -> dict[int, Path]:
    """Index -> file of every finished run in a campaign folder (partial files are not runs)."""
    d = Path(out) / RUNS_DIR
    found: dict[int, Path] = {}
    if d.is_dir():
        for p in d.iterdir():
            m = _RUN_RE.match(p.name)
            if m:
                found[int(m.group(1))] = p
    return found


def load_run(path: str | Path) -> dict[str, Any]:
    """A run file as a dict of arrays, with 'summary' parsed from JSON."""
    with np.load(path, allow_pickle=False) as f:
        out: dict[str, Any] = {k: f[k] for k in f.files}
    out["summary"] = json.loads(str(out["summary"]))
    return out


def manifest(scenario: Scenario, seed: int, nav: str) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "scenario": scenario.name,
        "source": scenario.source,
        "seed": int(seed),
        "nav": nav,
        "config_hash": config_hash(scenario),
    }


def check_or_create_manifest(folder: Path, want: dict[str, Any]) -> None:
    path = folder / MANIFEST
    if not path.exists():
        if finished_runs(folder):
            raise CampaignError(f"{folder}: holds run files but no {MANIFEST}; not a campaign folder of ours")
        folder.joinpath(RUNS_DIR).mkdir(parents=True, exist_ok=True)
        write_json(path, dict(want, created=time.strftime("%Y-%m-%dT%H:%M:%S%z")))
        return
    try:
        have = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise CampaignError(f"{path}: unreadable campaign manifest ({exc})") from None
    labels = {
        "format": "file format",
        "scenario": "scenario",
        "seed": "master seed",
        "nav": "nav",
        "config_hash": "scenario configuration (hash of the validated tables)",
    }
    diffs = [
        f"{labels[k]}: {have.get(k)!r} there, {want[k]!r} here" for k in labels if have.get(k) != want[k]
    ]
    if diffs:
        raise CampaignError(
            f"{folder} holds another campaign ({'; '.join(diffs)}); its runs cannot be mixed with these. "
            "Use another --out folder, or delete this one to start over."
        )
    folder.joinpath(RUNS_DIR).mkdir(parents=True, exist_ok=True)


def remove_partials(folder: Path) -> None:
    for p in (folder / RUNS_DIR).glob(f"*{_PARTIAL}-*"):
        with contextlib.suppress(OSError):
            p.unlink()
