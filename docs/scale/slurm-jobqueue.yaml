# dask-jobqueue configuration for tse3gnc campaigns on a SLURM cluster (docs/scale.md).
# Put it in ~/.config/dask/ (or pass it with DASK_CONFIG), then SLURMCluster(config_name="slurm")
# submits one batch job per `jobs`, each running 32 single-threaded dask workers on one node.
# Not run here (no SLURM on this machine); tests/python/test_campaign_scale_configs.py checks that
# dask-jobqueue loads it and writes the job script from it.
jobqueue:
  slurm:
    name: tse3gnc-mc
    cores: 32                  # cores per job (one node)
    processes: 32              # one worker process per core: the closed loop is one thread
    memory: 64GB               # a worker peaks near 100 MB (docs/benchmarks.md); 2 GB each is ample
    walltime: "04:00:00"
    queue: compute
    account: gnc
    interface: ib0             # the fast network between nodes
    local-directory: $TMPDIR
    job-extra-directives:
      - "--exclusive"
    job-script-prologue:
      - "source $HOME/tse3gnc/.venv/bin/activate"
      - "export OMP_NUM_THREADS=1"
    worker-extra-args:
      - "--lifetime=3h50m"     # leave the allocation before walltime; the campaign retries its tasks
      - "--lifetime-stagger=5m"
