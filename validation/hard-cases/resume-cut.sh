#!/usr/bin/env bash
# Resumes the stress corpus' runs that stress.sh's time limit cut (summary.json says
# "interrupted") to their end with `vibrobed resume`, one at a time, each within LIMIT_RESUME
# more seconds (default 1800), then summarises again: the table counts them as "completed
# after resume", with their whole wall time (a resumed run adds its wall time to the
# checkpoint's). ONLY, a regex of run directories (e.g. 'gamma1.2'), limits which are resumed.
# Usage: bash validation/hard-cases/resume-cut.sh (after stress.sh)
set -uo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
BIN="${BIN:-$REPO/target/release/vibrobed}"
OUT="$HERE/out"
for summary in "$OUT"/*/summary.json; do
  dir="$(dirname "$summary")"
  grep -q '"stopped": "interrupted"' "$summary" || continue
  [[ "$(basename "$dir")" =~ ${ONLY:-.} ]] || continue
  timeout "${LIMIT_RESUME:-1800}" "$BIN" resume "$dir" >/dev/null 2>>"$dir.err"
  code=$?
  printf '%-28s resumed: exit %s\n' "$(basename "$dir")" "$code"
done
python3 "$HERE/summarize.py" "$OUT" "$HERE"
