#!/usr/bin/env bash
# Local submit command for the cluster-generic executor: a stand-in for qsub/sbatch.
# Usage (by Snakemake): submit.sh RULE JOBSCRIPT. Runs the job script detached, its
# output in results/logs/cluster/, and prints the job id (the background PID).
set -euo pipefail
rule="$1"
jobscript="${!#}"
logdir="results/logs/cluster"
mkdir -p "$logdir"
nohup bash "$jobscript" > "$logdir/${rule}-$(basename "$jobscript" .sh).out" 2>&1 < /dev/null &
echo "$!"
