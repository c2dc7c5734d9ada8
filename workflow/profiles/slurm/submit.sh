#!/usr/bin/env bash
# sbatch wrapper for the SLURM profile: makes the log folder, submits, prints the job id.
set -euo pipefail
mkdir -p results/logs/slurm
sbatch --parsable "$@" | cut -d';' -f1
