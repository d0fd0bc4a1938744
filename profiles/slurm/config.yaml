# snakemake --profile profiles/slurm : every job through SLURM (snakemake-executor-plugin-slurm).
# Change for your cluster: the partition (and, where jobs must carry one, the account) below.
executor: slurm
jobs: 100
# 'squeue' works without SLURM accounting (no slurmdbd), provided MinJobAge in slurm.conf is long
# (minutes); where sacct works, 'sacct' gives better failure reasons.
slurm-status-command: squeue
# Remove this line and set slurm_account below if your cluster needs an account on every job.
slurm-no-account: true
default-resources:
  slurm_partition: "local"
  # slurm_account: "my-project"
  mem_mb: 2000
  runtime: 30
rerun-incomplete: true
latency-wait: 30
seconds-between-status-checks: 5
