"""The cluster configurations of docs/scale.md parse with the libraries' own loaders (where installed).

They cannot run here (no SLURM, no Kubernetes): dask-jobqueue writes the batch job script from the SLURM
file without submitting it, and the DaskCluster resource is checked against the operator's own
make_cluster_spec and the required fields of its custom resource definition.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

DOCS = Path(__file__).resolve().parents[2] / "docs" / "scale"


def _paths(x, prefix=()):
    """Every key path of a nested mapping (list items by position)."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _paths(v, (*prefix, i))


def test_slurm_configuration_gives_a_job_script():
    cfg = yaml.safe_load((DOCS / "slurm-jobqueue.yaml").read_text())
    assert set(cfg["jobqueue"]["slurm"]) >= {"cores", "processes", "memory", "walltime"}
    jq = pytest.importorskip("dask_jobqueue")
    import dask

    # merged over the library's defaults, as dask does with a file in ~/.config/dask
    with dask.config.set({f"jobqueue.slurm.{k}": v for k, v in cfg["jobqueue"]["slurm"].items()}):
        cluster = jq.SLURMCluster(
            config_name="slurm", interface=None, scheduler_options={"host": "127.0.0.1"}
        )
        try:
            script = cluster.job_script()
        finally:
            cluster.close()
    for line in ("#SBATCH -p compute", "#SBATCH -A gnc", "#SBATCH --cpus-per-task=32", "#SBATCH -t 04:00:00",
                 "#SBATCH --exclusive", "--nworkers 32", "--nthreads 1", "--lifetime=3h50m"):  # fmt: skip
        assert line in script, line


def test_kubernetes_daskcluster_matches_the_operator_spec():
    spec = yaml.safe_load((DOCS / "daskcluster.yaml").read_text())
    assert spec["apiVersion"] == "kubernetes.dask.org/v1" and spec["kind"] == "DaskCluster"
    # the custom resource's required fields (dask_kubernetes/operator/customresources/templates.yaml)
    assert {"scheduler", "worker"} <= set(spec["spec"])
    assert {"spec", "service"} <= set(spec["spec"]["scheduler"]) and "spec" in spec["spec"]["worker"]
    args = spec["spec"]["worker"]["spec"]["containers"][0]["args"]
    assert args[:2] == ["dask", "worker"] and args[args.index("--nthreads") + 1] == "1"
    op = pytest.importorskip("dask_kubernetes.operator")
    from dask_kubernetes.operator.validation import validate_cluster_name

    validate_cluster_name(spec["metadata"]["name"])
    ref = op.make_cluster_spec(
        name=spec["metadata"]["name"],
        image=spec["spec"]["worker"]["spec"]["containers"][0]["image"],
        n_workers=spec["spec"]["worker"]["replicas"],
        resources={"requests": {"cpu": "1", "memory": "1Gi"}, "limits": {"cpu": "1", "memory": "1Gi"}},
    )
    missing = sorted(str(p) for p in set(_paths(ref)) - set(_paths(spec)) if "env" not in p)
    assert not missing, missing  # every field the operator's own spec has (ours adds --nthreads, limits)
