#!/usr/bin/env bash
# Sensitivity of λ, the shock fronts and the Mach numbers to the model's and the statistics'
# free choices (issue 5: "find out why vibrobed differs from the paper"): one change at a time
# against the defaults, seeds 1–3 (1–2 for the width scan), 20 transient + 100 sampled cycles
# (half the paper's sampling, to fit the scan into about 40 min on 2 cores). Runs go to
# out/sensitivity/<variant>-seed-<s>/; a run whose summary.json exists is not repeated, so an
# interrupted scan resumes (delete out/sensitivity to run it afresh). Then sensitivity.py writes
# validation/paper/sensitivity.md from every run in out/sensitivity.
# Environment: VARIANTS, a regex of the variants to run (default all; e.g. the restitution scan:
# VARIANTS='default|constant|law-'); REPORT, the table to write (default sensitivity.md);
# LIMIT, a wall-time limit per run in s (default 0: none; a run cut by it ends `interrupted`);
# BIN, the binary to run (default: target/release/vibrobed, built first); WORKERS, runs at once (default 2).
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -n "${BIN:-}" ] || cargo build --release --quiet
bin="${BIN:-target/release/vibrobed}"
out=out/sensitivity
mkdir -p "$out"

# variant | scene | seeds | overrides (each a --set argument; none for the defaults). Left out:
# the structured bottom with rotation.walls=Smooth, whose runs crawl in a TC chatter in the gaps
# (validation/paper/README.md, "Robustness").
variants=$(cat <<'TABLE'
g4-default        huang-fig1            1,2,3
g4-walls-smooth   huang-fig1            1,2,3  rotation.walls=Smooth
g4-rotation-off   huang-fig1            1,2,3  rotation=Off
g4-delta-disk     huang-fig1            1,2,3  rotation.delta=0.3333333333333333
g4-constant-e     huang-fig1            1,2,3  restitution=Constant(0.75)
g4-constant-0.9   huang-fig1            1,2,3  restitution=Constant(0.9)
g4-law-b0.5       huang-fig1            1,2,3  restitution.b=1.1
g4-law-b2         huang-fig1            1,2,3  restitution.b=4.4
g4-law-v0-0.5     huang-fig1            1,2,3  restitution.v0_m_s=0.027124
g4-law-v0-2       huang-fig1            1,2,3  restitution.v0_m_s=0.108499
g4-tc-1e-6        huang-fig1            1,2,3  collapse.response=Tc(contact_fraction:1e-6)
g4-hertz-glass    huang-fig1            1,2,3  collapse.response=Hertz(young_pa:6.3e10,poisson:0.23)
g4-constant-0.5-hertz huang-fig1        1,2,3  restitution=Constant(0.5) collapse.response=Hertz(young_pa:6.3e10,poisson:0.23)
g4-resting-off    huang-fig1            1,2,3  resting.speed_m_s=0
g4-resting-1e-3   huang-fig1            1,2,3  resting.speed_m_s=1e-3
g4-depth-10       huang-fig1            1,2,3  disks.count=2000
g4-depth-15       huang-fig1            1,2,3  disks.count=3000
g4-periodic       huang-fig1            1,2,3  container.sides=Periodic
g4-width-160      huang-fig1            1,2    container.width_d=160 disks.count=2000
g4-width-180      huang-fig1            1,2    container.width_d=180 disks.count=2250
g4-width-220      huang-fig1            1,2    container.width_d=220 disks.count=2750
g4-width-240      huang-fig1            1,2    container.width_d=240 disks.count=3000
g4-perframe       huang-fig1            1,2,3  statistics.temperature=PerFrame
g4-num-0.78       huang-fig1            1,2,3  statistics.close_packing_fraction=0.78
g4-min-count-0.5  huang-fig1            1,2,3  statistics.mach_min_count=0.5
g4-perframe-min   huang-fig1            1,2,3  statistics.temperature=PerFrame statistics.mach_min_count=0.5
g4-np-100         huang-fig1            1,2,3  sampling.frames_per_period=100
g4-cells-4x1      huang-fig1            1,2,3  statistics.cell_width_d=4
g4-cells-2x0.5    huang-fig1            1,2,3  statistics.cell_height_d=0.5
g3-default        huang-fig2-flat       1,2,3
g3-walls-smooth   huang-fig2-flat       1,2,3  rotation.walls=Smooth
g3-constant-e     huang-fig2-flat       1,2,3  restitution=Constant(0.75)
g3-constant-0.9   huang-fig2-flat       1,2,3  restitution=Constant(0.9)
g3-hertz-glass    huang-fig2-flat       1,2,3  collapse.response=Hertz(young_pa:6.3e10,poisson:0.23)
g3-law-b0.5       huang-fig2-flat       1,2,3  restitution.b=1.1
g3-law-b2         huang-fig2-flat       1,2,3  restitution.b=4.4
g3-law-v0-0.5     huang-fig2-flat       1,2,3  restitution.v0_m_s=0.027124
g3-law-v0-2       huang-fig2-flat       1,2,3  restitution.v0_m_s=0.108499
g3-periodic       huang-fig2-flat       1,2,3  container.sides=Periodic
g3-depth-10       huang-fig2-flat       1,2,3  disks.count=2000
g3-depth-15       huang-fig2-flat       1,2,3  disks.count=3000
s3-default        huang-fig2-structured 1,2,3
TABLE
)

jobs=()
while read -r variant scene seeds sets; do
    [ -z "$variant" ] && continue
    [[ "$variant" =~ ${VARIANTS:-.} ]] || continue
    for seed in ${seeds//,/ }; do
        [ -f "$out/$variant-seed-$seed/summary.json" ] && continue
        args="--set seed=$seed --set run.cycles=100"
        for s in $sets; do args="$args --set $s"; done
        jobs+=("$variant-seed-$seed scenarios/$scene.ron $args")
    done
done <<< "$variants"
echo "${#jobs[@]} runs to do"
printf '%s\n' "${jobs[@]}" | xargs -P "${WORKERS:-2}" -L 1 sh -c \
    'dir=$0; scene=$1; shift; timeout "'"${LIMIT:-0}"'" "'"$bin"'" run "$scene" "$@" --out "'"$out"'/$dir" --force \
         > "'"$out"'/$dir.log" 2>&1 || echo "$dir failed (see '"$out"'/$dir.log)"'
report="validation/paper/${REPORT:-sensitivity.md}"
python3 validation/paper/sensitivity.py "$out" > "$report"
echo "wrote $report"
