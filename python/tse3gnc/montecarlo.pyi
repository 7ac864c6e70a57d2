from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .scenario import Scenario

FORMAT: int
MANIFEST: str
RUNS_DIR: str

class CampaignError(ValueError): ...

def chi2_quantile(p: float, dof: float) -> float: ...
def chi2_mean_band(dof: int, runs: int, level: float = 0.95) -> tuple[float, float]: ...
def consistency(
    values: np.ndarray, dof: int, level: float = 0.95, mask: np.ndarray | None = None
) -> dict[str, Any]: ...
def run_seed(seed: int, index: int) -> tuple[int, np.random.Generator]: ...
def simulate(scenario: Scenario, seed: int, index: int, nav: str | None = None) -> dict[str, np.ndarray]: ...
def config_hash(scenario: Scenario) -> str: ...
def finished_runs(out: str | Path) -> dict[int, Path]: ...
def load_run(path: str | Path) -> dict[str, Any]: ...
def campaign_statistics(
    out: str | Path, runs: int | None = None, figures: bool = True, level: float = 0.95
) -> tuple[dict[str, Any], dict[str, np.ndarray]]: ...
def montecarlo(
    scenario: Scenario | str,
    runs: int,
    workers: int | None = None,
    scheduler: str | None = None,
    out: str | Path | None = None,
    seed: int = 0,
    nav: str | None = None,
    progress: bool = True,
    batch: int | None = None,
    retries: int = 3,
    figures: bool = True,
    filter: str | None = None,
) -> dict[str, Any]: ...
def _run_batch(
    scenario: Scenario, seed: int, indices: Sequence[int], nav: str | None
) -> list[tuple[int, Any]]: ...
