# Cluster execution through the cluster-generic executor plugin
# (pip install snakemake-executor-plugin-cluster-generic), the path a cluster job takes:
#   snakemake --profile workflow/profiles/cluster-generic
# Every job is written to a job script and handed to the submit command, which must
# print a job id. Here the submit command is submit.sh beside this file: it runs the job
# script in the background on this machine (a stand-in for qsub/sbatch, used by the
# test suite). Job completion is seen through Snakemake's marker files (shared file
# system), so no status command is needed. For SLURM see ../slurm/.
executor: cluster-generic
cluster-generic-submit-cmd: "bash workflow/profiles/cluster-generic/submit.sh {rule}"
jobs: 4
latency-wait: 10
max-status-checks-per-second: 5
