#!/usr/bin/env bash
# Sensitivity of λ, the shock fronts and the Mach numbers to the model's and the statistics'
# free choices (issue 5: "find out why vibrobed differs from the paper"): one change at a time
# against the defaults, seeds 1–3 (1–2 for the width scan), 20 transient + 100 sampled cycles.
# The variants are the sweep file scenarios/sweeps/sensitivity.ron (122 runs, about 40 min per
# 100 sampled cycles of each on a 2-core machine); `vibrobed sweep` runs them into
# out/sensitivity-sweep/points/ and skips the points that finished, so an interrupted scan
# resumes; then sensitivity.py writes validation/paper/sensitivity.md from every finished point.
# A subset: a smaller sweep file (copy the grids you want). The same file runs on a cluster:
# `vibrobed sweep scenarios/sweeps/sensitivity.ron --out DIR --slurm`, then DIR/slurm/submit.sh.
# Environment: REPORT, the table to write (default sensitivity.md); BIN, the binary (default
# target/release/vibrobed, built first); WORKERS, runs at once (default 2); OUT, the sweep
# directory (default out/sensitivity-sweep; the older out/sensitivity layout is read too).
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -n "${BIN:-}" ] || cargo build --release --quiet
bin="${BIN:-target/release/vibrobed}"
out="${OUT:-out/sensitivity-sweep}"
status=0
"$bin" sweep scenarios/sweeps/sensitivity.ron --out "$out" --workers "${WORKERS:-2}" || status=$?
# Exit code 3: some point stopped early (e.g. the constant-e collapse): it is in the table.
[ "$status" = 0 ] || [ "$status" = 3 ] || exit "$status"
report="validation/paper/${REPORT:-sensitivity.md}"
python3 validation/paper/sensitivity.py "$out" > "$report"
echo "wrote $report"
