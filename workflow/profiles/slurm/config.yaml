# SLURM clusters, through the cluster-generic executor plugin and sbatch:
#   pip install snakemake-executor-plugin-cluster-generic
#   snakemake --profile workflow/profiles/slurm
# Run it from the repository root on a login node whose file system the compute nodes
# share (the marker files and results/ must be visible to both). Adjust the partition
# and account below, or add them with --cluster-generic-submit-cmd on the command line.
# (The dedicated snakemake-executor-plugin-slurm works too: `executor: slurm`.)
executor: cluster-generic
cluster-generic-submit-cmd: >-
  bash workflow/profiles/slurm/submit.sh
  --job-name=gwpaper-{rule}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --output=results/logs/slurm/{rule}-%j.out
cluster-generic-status-cmd: "bash workflow/profiles/slurm/status.sh"
cluster-generic-cancel-cmd: "scancel"
jobs: 100
latency-wait: 60
max-status-checks-per-second: 2
default-resources:
  mem_mb: 2000
  runtime: 30      # minutes; the slowest case (eight units) takes well under one
