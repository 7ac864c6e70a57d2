"""Monte Carlo campaigns on Dask distributed: dispersed closed-loop runs, resumable, with consistency stats.

``tse3gnc.campaign.montecarlo(scenario, runs, ...)`` (also ``tse3gnc.montecarlo``) runs a campaign. The
modules form a one-way graph::

    seeds -> simulate -> execution -> driver
    storage -----------------^          ^
    figures -> statistics --------------'

A campaign is a folder::

    manifest.json          scenario, master seed, nav, hash of the scenario config (makes runs comparable)
    runs/run_000123.npz    one file per finished run (time series for the statistics + its JSON summary)
    summary.json           statistics across the finished runs
    nees.png, envelopes.png, convergence.png

Run i draws everything from ``numpy.random.SeedSequence(seed).spawn(runs)[i]`` (seeds.run_seed), so its
result does not depend on the number of workers, on the order of completion, or on ``runs`` itself (a
campaign can be extended later with a larger ``runs``). Each finished run is written by the client at once
(a temporary name, then ``os.replace``), so a campaign killed at any point keeps every finished run;
rerunning the same command skips them. The manifest guards against mixing campaigns: a folder made with
another scenario, seed, nav or scenario content is an error.
"""

from __future__ import annotations

from .driver import montecarlo
from .seeds import run_seed
from .simulate import simulate
from .statistics import campaign_statistics, consistency
from .storage import CampaignError, config_hash, finished_runs, load_run

__all__ = [
    "montecarlo",
    "CampaignError",
    "run_seed",
    "simulate",
    "consistency",
    "campaign_statistics",
    "finished_runs",
    "load_run",
    "config_hash",
]
