#!/usr/bin/env bash
# Status command for the SLURM profile: JOBID -> running | success | failed.
set -uo pipefail
jobid="$1"
state=$(sacct -j "$jobid" --format=State --noheader --parsable2 2>/dev/null | head -n1 | cut -d' ' -f1)
if [[ -z "$state" ]]; then
  state=$(scontrol show job "$jobid" 2>/dev/null | grep -oP 'JobState=\K\S+' || true)
fi
case "$state" in
  COMPLETED) echo success ;;
  PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED|"") echo running ;;
  *) echo failed ;;
esac
