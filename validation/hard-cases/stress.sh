#!/usr/bin/env bash
# The stress corpus of issue 11, run with the release binary: every hard scene class, seeds 1-5
# (the five the issue asks; SEEDS="1 2 3" and SEEDS="4 5" in two shells use both cores), 20 cycles (or the scene's length), each run
# limited to LIMIT=60 s of wall time (LIMIT_HERTZ=300 s for the dissipative layers, Constant(e <= 0.5); timeout's SIGTERM makes the run checkpoint and stop
# `interrupted`, which the table reports as the time limit). Writes
# runs.csv (one row per run) and table.md (per class: how the runs ended, wall time, events per
# cycle, the TC-regularised fraction of collisions, collapse episodes, deepest overlap, ledger).
# Resumable: a run whose summary.json exists is not run again (delete out/ to start over).
# ONLY: a regex of the run labels to run (default: all).
# Usage: cargo build --release && bash validation/hard-cases/stress.sh
set -uo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
BIN="${BIN:-$REPO/target/release/vibrobed}"
OUT="$HERE/out"
SEEDS=(${SEEDS:-1 2 3 4 5})
LIMIT=${LIMIT:-60}
mkdir -p "$OUT"
SHORT=(--set run.transient_cycles=0 --set run.cycles=20)

# one CLASS LABEL [vibrobed run arguments...]: the run of one seed each.
one() {
  local class="$1" label="$2"; shift 2
  [[ "$label" =~ ${ONLY:-.} ]] || return 0
  for seed in "${SEEDS[@]}"; do
    local dir="$OUT/$label-s$seed"
    [[ -f "$dir/summary.json" ]] && continue
    timeout "$LIMIT" "$BIN" run "$@" --set "seed=$seed" --out "$dir" --force >/dev/null 2>"$OUT/$label-s$seed.err"
    local code=$?
    echo "$class,$label,$seed,$code" >> "$OUT/codes.csv"
    printf '%-28s seed %s: exit %s\n' "$label" "$seed" "$code"
  done
}

# A constant restitution runs with its default response, the TC model's Hertz contact time of
# glass (README, "Inelastic collapse and the TC model"); the strongly dissipative layers take
# longer than the limit of the others.
for e in 0.0 0.3 0.5; do
  LIMIT=${LIMIT_HERTZ:-300} one "paper, Constant(e)" "paper-e$e" "${SHORT[@]}" --set "restitution=Constant($e)"
done
for e in 0.75 0.9; do one "paper, Constant(e)" "paper-e$e" "${SHORT[@]}" --set "restitution=Constant($e)"; done
one "paper, its law" "paper-law" "${SHORT[@]}"
# The paper's law with the Hertz contact time of glass (not its default).
GLASS='collapse.response=Hertz(young_pa: 6.3e10, poisson: 0.23)'
one "paper, its law, Hertz" "paper-law-hertz" "${SHORT[@]}" --set "$GLASS"
for g in 0.5 0.9 1.2 20; do one "paper, Γ" "paper-gamma$g" "${SHORT[@]}" --set "drive.gamma=$g"; done
for walls in Reverse Smooth; do
  one "structured bottom" "structured-$walls" "$REPO/scenarios/huang-fig2-structured.ron" "${SHORT[@]}" --set "rotation.walls=$walls"
done
for w in 10 20 40; do
  for v in 1e-4 1e-3; do
    one "narrow box" "box$w-rest$v" "${SHORT[@]}" --set "container.width_d=$w" --set "disks.count=$((2500 * w / 200))" \
      --set "resting.speed_m_s=$v"
  done
done
one "Hexagonal(0.85) on a plate" "hexagonal" "${SHORT[@]}" --set disks.count=500 --set container.width_d=40 \
  --set container.height_d=40 --set 'disks.placement=Hexagonal(0.85)' --set drive.gamma=0.5
one "zig-zag column" "zigzag-column" "$REPO/scenarios/collapse-column.ron" "${SHORT[@]}" --set 'collapse.response=Tc(contact_fraction: 1e-9)' \
  --set run.max_events=50000000
one "upright column" "upright-column" "$HERE/upright-column.ron" "${SHORT[@]}"
for e in 0.3 0.5 0.7 0.9 0.95; do
  for sides in Periodic Walls; do
    extra=()
    [[ $sides == Walls ]] && extra=(--set container.sides=Walls --set bottom=Flat)
    one "cooling gas, $sides" "gas-$sides-e$e" "$REPO/scenarios/collapse-cooling-gas.ron" --set run.cycles=1 \
      --set run.max_events=50000000 --set "restitution=Constant($e)" --set 'collapse.response=Tc(contact_fraction: 1e-9)' "${extra[@]}"
  done
done
for e in 0.3 0.5; do
  one "cooling gas, Walls, Hertz" "gas-Walls-e$e-hertz" "$REPO/scenarios/collapse-cooling-gas.ron" --set run.cycles=1 \
    --set run.max_events=50000000 --set "restitution=Constant($e)" --set "$GLASS" --set container.sides=Walls --set bottom=Flat
done

python3 "$HERE/summarize.py" "$OUT" "$HERE"
