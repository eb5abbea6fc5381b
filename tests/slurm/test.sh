#!/usr/bin/env bash
# `vibrobed sweep --slurm` on a real one-node Slurm cluster (cluster.sh): a 4-task job array of
# tiny scenes and its gather job, submitted with `sbatch --wait`; every point must complete and
# collected.csv hold the four. The daemons are stopped by their pids whatever happens.
# Usage: tests/slurm/test.sh [VIBROBED] (default target/debug/vibrobed, which `cargo test` builds).
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-target/debug/vibrobed}")
work=$(mktemp -d)
trap 'bash tests/slurm/cluster.sh stop "$work/cluster"; rm -rf "$work"' EXIT
eval "$(bash tests/slurm/cluster.sh start "$work/cluster")"
cp tests/slurm/four.ron "$work/four.ron"
"$bin" sweep "$work/four.ron" --out "$work/sweep" --slurm
started=$(date +%s)
if ! timeout 300 "$work/sweep/slurm/submit.sh" --wait; then
  echo "slurm test: the array or its gather job failed; logs:" >&2
  tail -n 5 "$work"/sweep/logs/* "$work/cluster/slurmctld.log" >&2 || true
  exit 1
fi
completed=$(grep -c ',completed,' "$work/sweep/collected.csv" || true)
if [ "$completed" != 4 ]; then
  echo "slurm test: $completed of 4 points completed:" >&2
  cat "$work/sweep/collected.csv" >&2
  exit 1
fi
echo "slurm test: 4 array tasks and the gather job completed in $(( $(date +%s) - started )) s"
