#!/usr/bin/env bash
# Regenerates validation/paper: the paper's three scenes (flat Γ = 4, flat Γ = 3, structured
# Γ = 3; 20 + 200 cycles, 2500 disks) for seeds 1–3 with the event scheme, onset runs from rest
# (no transient, 40 cycles sampled) for seeds 1–3, the figures of seed 1, and table.md
# (vibrobed against the paper), temperatures.md (T_x, T_z through the cycle at Γ = 4), then the
# sensitivity scan (sensitivity.sh → sensitivity.md).
# Two runs at a time; 13 min on 2 cores, plus 67.5 min for the scan (resumable; both on 2026-12-24).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
out=out/paper
mkdir -p "$out"
jobs=()
for scene in huang-fig1 huang-fig2-flat huang-fig2-structured; do
    for seed in 1 2 3; do
        jobs+=("$scene $seed")
    done
done
for scene in huang-fig1 huang-fig2-flat huang-fig2-structured; do
    for seed in 1 2 3; do
        jobs+=("$scene-onset $seed $scene")
    done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 sh -c \
    'scene=${2:-$0}; extra=""; [ -n "${2:-}" ] && extra="--set run.transient_cycles=0 --set run.cycles=40";
     target/release/vibrobed run "scenarios/$scene.ron" --set "seed=$1" $extra --out "'"$out"'/$0-seed-$1" --force \
         > "'"$out"'/$0-seed-$1.log" 2>&1'
target/release/vibrobed plot "$out/huang-fig1-seed-1" --out validation/paper/figures/fig1-flat-gamma4
target/release/vibrobed plot "$out/huang-fig2-flat-seed-1" "$out/huang-fig2-structured-seed-1" \
    --out validation/paper/figures/fig2-flat-vs-structured-gamma3
target/release/vibrobed plot "$out/huang-fig1-seed-1" --figure 4 --out validation/paper/figures/fig4-temperatures-gamma4
python3 validation/paper/table.py "$out" > validation/paper/table.md
python3 validation/paper/temperatures.py "$out"/huang-fig1-seed-[123] > validation/paper/temperatures.md
echo "wrote validation/paper/table.md, temperatures.md and validation/paper/figures/"
validation/paper/sensitivity.sh
