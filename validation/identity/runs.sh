#!/usr/bin/env bash
# Short runs of both schemes, flat and structured, for checking that a refactoring changes no
# output byte: run it with the binary before and after, then compare the two directories
# (every CSV byte for byte, summary.json but its wall-time and per-second keys).
#   bash validation/identity/runs.sh BIN OUT        # prints the four state_sha256
#   bash validation/identity/runs.sh BIN OUT OTHER  # also compares OUT with an earlier OTHER
set -euo pipefail
BIN=$1 OUT=$2 OTHER=${3:-}
S="$(cd "$(dirname "$0")/../.." && pwd)/scenarios"
mkdir -p "$OUT"
short=(--set run.transient_cycles=1 --set run.cycles=2)
step=(--scheme step --dt 2e-5 --set run.transient_cycles=0.5 --set run.cycles=0.5)
"$BIN" run "${short[@]}" --out "$OUT/ev-flat" --force >/dev/null 2>&1
"$BIN" run "$S/huang-fig2-structured.ron" "${short[@]}" --out "$OUT/ev-str" --force >/dev/null 2>&1
"$BIN" run "${step[@]}" --out "$OUT/st-flat" --force >/dev/null 2>&1
"$BIN" run "$S/huang-fig2-structured.ron" "${step[@]}" --out "$OUT/st-str" --force >/dev/null 2>&1
for run in ev-flat ev-str st-flat st-str; do
    echo "$run $(grep -o '"state_sha256": "[0-9a-f]*"' "$OUT/$run/summary.json" | cut -d'"' -f4)"
done
[ -z "$OTHER" ] && exit 0
differ=0
for run in ev-flat ev-str st-flat st-str; do
    for file in "$OTHER/$run"/*; do
        name=$(basename "$file")
        if [ "$name" = summary.json ]; then
            diff -q <(grep -v 'wall_time\|per_second' "$file") <(grep -v 'wall_time\|per_second' "$OUT/$run/$name") >/dev/null \
                || { echo "differs: $run/$name"; differ=1; }
        elif [ -d "$file" ]; then
            diff -rq "$file" "$OUT/$run/$name" >/dev/null || { echo "differs: $run/$name/"; differ=1; }
        else
            cmp -s "$file" "$OUT/$run/$name" || { echo "differs: $run/$name"; differ=1; }
        fi
    done
done
[ $differ = 0 ] && echo "every output byte equal"
exit $differ
