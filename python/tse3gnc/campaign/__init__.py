"""Monte Carlo campaigns on Dask distributed: dispersed closed-loop runs, streaming statistics, one store.

``montecarlo(scenario, runs, ...)`` (also ``tse3gnc.montecarlo``) runs or resumes a campaign;
``open_campaign(out)`` opens its store as two xarray Datasets; ``report(out)`` re-derives its summary and
figures without re-running (``tse3gnc report OUT``). ``simulate(scenario, seed, i)`` is run i (its row and
series); ``run_config`` and ``closed_loop`` are its two halves, for a replay of run i in full (the viewer).
The modules form a one-way graph::

    seeds, moments -> simulate -> storage -> statistics -> figures -> report -> execution -> driver

**Runs.** Run i draws everything from ``numpy.random.SeedSequence(seed).spawn(runs)[i]`` (seeds.run_seed),
so it does not depend on the number of workers, the order of completion or ``runs`` (a campaign can be
extended). Each worker reduces its batch of runs to per-time-step sufficient statistics (moments.Moments:
counts, double-double sums and sums of squares, minima, maxima of the errors, NEES, NIS and control
effort) and scalar rows; the client merges them (memory flat in the number of runs) and appends them to
the store, one atomic commit per batch (storage). Quantiles of per-run scalars are exact (np.nanquantile
over the stored rows).

**The store** ``out/campaign.zarr`` (a folder or any fsspec URL) beside ``summary.json``, ``nees.png``,
``envelopes.png``, ``convergence.png``. Retention policy (``[dispersions] retention`` or the
``retention`` argument): "summary" (scalars only), "decimated" (series every 10th sample) or "full".

``open_campaign(out)`` returns ``(runs, stats)``:

- ``runs``, along ``run`` (the run index, sorted): ``sim_seed``; the summary scalars ``pos_err0_m``,
  ``t_pos_5pct_s``, ``t_pos_1pct_s``, ``t_att_5deg_s``, ``t_att_1deg_s`` (NaN: never), ``pos_err_late_rms_m``,
  ``att_err_late_rms_deg``, ``frac_inside_3sigma``, ``mean_nis``, ``mean_nees``, ``est_rms_theta_deg``,
  ``est_rms_r_m``, ``est_rms_omega_dps``, ``est_rms_v_mps``, ``peak_force_N``, ``peak_torque_Nm``,
  ``delta_v_mps``, ``t_collision_s``, ``min_surface_level``, ``updates_gated``, ``meas_dropped``,
  ``meas_repeated``, ``stale_rejected``, ``gate_recoveries``, ``completed``, ``collided``, ``nis_dof``,
  ``samples``; the timings ``setup_s``, ``loop_s`` (the C++ loop), ``post_s`` (Python post-processing and
  reduction), ``worker_s`` (the whole run on the worker), ``store_s`` (the client's write, per run),
  ``loop_cpu_s`` and ``cpu_s`` (CPU seconds of the loop and of the whole run: unaffected by other load); the
  dispersed values: truth-only ``dtheta_rad``, ``dr_m``, ``domega_rps``, ``dv_mps`` (run, 3),
  ``mass_scale``, ``inertia_scale`` (run, 3), ``mu_scale``, ``c20_scale``, ``c22_scale``, and one variable
  per path entry named by its path with "." -> "_" (``spacecraft_mass_kg``; ``<name>_choice``, the index,
  for a choice among non-numbers). With "decimated" or "full": ``pos_err``, ``att_err``, ``est_pos_err``,
  ``est_att_err``, ``nees``, ``nis``, ``force``, ``torque`` (run, time) and ``err``, ``sigma``
  (run, time, component), float32. ``runs.attrs["manifest"]``: scenario, seed, nav, filter, retention.
- ``stats``, along ``time`` (the full grid, all committed runs): for each series S of the list above
  ``S_count``, ``S_mean``, ``S_std`` (ddof 1), ``S_rms``, ``S_min``, ``S_max`` (the envelope), ``S_lo`` and
  ``S_hi`` (mean -+ 1.96 sd, the 95 % band of a normal spread, clipped to the envelope);
  ``nees_band_lo``, ``nees_band_hi``, ``nees_inside`` and the same for ``nis`` (the chi-square 95 % band
  of the mean over ``S_count`` runs, from the C++ ``tse3gnc.filter.chi2_interval``); ``rms_err`` and
  ``mean_sigma`` (time, component): RMS estimation error and RMS filter sigma per component.
"""

from __future__ import annotations

from .driver import montecarlo
from .moments import Moments
from .report import open_campaign, report
from .seeds import run_seed
from .simulate import closed_loop, run_config, simulate
from .statistics import consistency
from .storage import CampaignError, config_hash

__all__ = [
    "montecarlo",
    "open_campaign",
    "report",
    "CampaignError",
    "Moments",
    "run_seed",
    "simulate",
    "run_config",
    "closed_loop",
    "consistency",
    "config_hash",
]
