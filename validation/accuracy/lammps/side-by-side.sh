#!/bin/sh
# Steps per second of vibrobed's time-driven scheme and of the LAMMPS stand-in (in.paper) on
# the paper scene's 2500 disks, run back to back on this machine; then wall seconds per drive
# cycle of LAMMPS and of vibrobed's event scheme. One run each.
#
#   validation/accuracy/lammps/side-by-side.sh [VIBROBED [LMP]]
#
# VIBROBED defaults to target/release/vibrobed (build it with cargo build --release), LMP to lmp
# (Debian: apt-get install lammps). SKIP_EVENT=1 leaves out the event scheme's 10 cycles.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
vibrobed=${1:-target/release/vibrobed}
lmp=${2:-lmp}
settle=20000
steps=4000
lammps_dt=5.0e-7
cycle_s=0.05
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A number from a summary.json, by its dotted path.
json() {
    python3 -c 'import json, sys
value = json.load(open(sys.argv[1]))
for key in sys.argv[2].split("."):
    value = value[key]
print(value)' "$1" "$2"
}

# (a) LAMMPS: the timed run is the last "Loop time of S on 1 procs for N steps".
"$lmp" -in "$here/in.paper" -log "$work/log.lammps" -screen none \
    -var settle "$settle" -var steps "$steps" -var dt "$lammps_dt"
lammps_sps=$(awk '/^Loop time of/ { s = $4; n = $9 } END { printf "%.0f", n / s }' "$work/log.lammps")
contacts=$(awk '/^Step/ { on = 1; next } /^Loop/ { on = 0 } on && NF == 4 { c = $4 } END { print c }' "$work/log.lammps")
echo "LAMMPS gran/hooke/history, dt $lammps_dt s: $lammps_sps steps/s ($steps steps after $settle; $contacts contacts a disk)"

# (b) vibrobed's step scheme on the built-in paper scene at each dt: 1 + 2 cycles from rest
# (the layer falls onto the plate in the first 1.6 cycles), and the bed alone, cycles 2 to 4,
# as the difference of a 1 + 3 and a 1 + 1 cycle run.
step_run() {
    "$vibrobed" run --scheme step --dt "$1" --set run.transient_cycles=1 --set run.cycles="$2" \
        --out "$work/step-$1-$2" >/dev/null 2>&1
}
for dt in 1e-5 2e-6; do
    step_run "$dt" 2
    step_run "$dt" 1
    step_run "$dt" 3
    summary="$work/step-$dt-2/summary.json"
    short="$work/step-$dt-1/summary.json"
    long="$work/step-$dt-3/summary.json"
    awk -v dt="$dt" -v l="$lammps_sps" -v s="$(json "$summary" step.steps_per_second)" \
        -v n="$(json "$summary" step.steps)" \
        -v n1="$(json "$short" step.steps)" -v w1="$(json "$short" wall_time_s)" \
        -v n3="$(json "$long" step.steps)" -v w3="$(json "$long" wall_time_s)" 'BEGIN {
            bed = (n3 - n1) / (w3 - w1)
            printf "vibrobed step scheme, dt %s s: %.0f steps/s (%d steps from rest), ratio to LAMMPS %.2f;", dt, s, n, s / l
            printf " bed alone %.0f steps/s, ratio %.2f\n", bed, bed / l
        }'
done

# Wall seconds per drive cycle: LAMMPS needs cycle/dt steps of its own.
awk -v l="$lammps_sps" -v dt="$lammps_dt" -v c="$cycle_s" \
    'BEGIN { printf "LAMMPS: %.0f steps a cycle, %.1f s a cycle\n", c / dt, c / dt / l }'
if [ "${SKIP_EVENT:-0}" != 1 ]; then
    "$vibrobed" run --set run.transient_cycles=0 --set run.cycles=10 --out "$work/event" >/dev/null 2>&1
    wall=$(json "$work/event/summary.json" wall_time_s)
    awk -v w="$wall" 'BEGIN { printf "vibrobed event scheme: %.2f s a cycle (10 cycles from rest)\n", w / 10 }'
fi
