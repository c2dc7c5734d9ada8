# SLURM clusters, through Snakemake's SLURM executor plugin (pip install -e '.[test]'
# installs it, or pip install snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm
# Run it from the repository root on a login node whose file system the compute nodes
# share; every job is one sbatch job (tests/test_cluster_slurm.py runs this profile on
# a one-node cluster).
#
# What a real site sets (uncomment under default-resources, or add on the command line,
# e.g. --default-resources slurm_account=abc123):
#   slurm_account    sbatch -A; most sites require one. Without it the plugin tries to
#                    guess one from sacct and otherwise submits without.
#   slurm_partition  sbatch -p; without it the site's default partition.
# and, where the site has no accounting database (sacct finds no jobs):
#   slurm-status-command: squeue   (needs MinJobAge >= 3 x the first status check delay)
executor: slurm
jobs: 100
latency-wait: 60
# SLURM logs beside the rules' own logs; the plugin keeps those of failed jobs only.
slurm-logdir: results/logs/slurm

# Resources, from the benchmark logs of a full build on the two-core development machine
# (results/logs/**/*.benchmark.tsv; rules that write none were benchmarked the same way
# once). Peak RSS of a rule's own process: 96-462 MB; wall time: 1-24 s (a design chunk, 20
# speeds of units in 4 jobs, up to 63 s on a loaded machine: 13-15 s of CPU). A SLURM job
# also holds two Snakemake processes (the job step and the job itself), measured at
# about 180 MB more; memory = 2 x (peak + 180 MB), rounded up to 100 MB. Runtime is in
# minutes: 10 is more than 24 x the slowest job (a job of cases, the viaduct's units: 25 s), room for
# slower nodes and larger studies. Every rule runs one thread (the Snakefile pins BLAS
# to one), so each job asks for one CPU (sbatch --cpus-per-task from threads).
default-resources:
  # slurm_account: "abc123"
  # slurm_partition: "short"
  mem_mb: 800        # every other rule peaks at <= 214 MB (the jobs of cases, solve_<study>_<k>, set their own: 1300)
  runtime: 10
set-resources:
  verification_montecarlo:
    mem_mb: 1000     # peak 305 MB (eight units, 4000 samples)
  response_surface_chunk:
    mem_mb: 1000     # peak 301 MB (one of 4 chunks of the 49 x 37 grid)
  response_surface_figure:
    mem_mb: 900      # peak 250 MB
  verification_lag_table:
    mem_mb: 900      # peak 222 MB
  design_chunk:
    mem_mb: 900      # peak 248 MB (one of 4 chunks of HSLM-A1's 20 speeds as units)
