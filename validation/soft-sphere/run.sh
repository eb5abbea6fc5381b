#!/usr/bin/env bash
# The soft-sphere peer of the Fig. 1 scene on the same statistics (README.md here):
#   1. vibrobed writes the scene's start (t = 0) and initial.py turns it into a LAMMPS data file;
#   2. LAMMPS runs in.fig1 (TRANSIENT + CYCLES drive cycles) and dumps every statistics frame;
#   3. `vibrobed analyze` computes the paper's statistics of the dump;
#   4. vibrobed's event scheme runs the same shortened scene, seeds 1-3 (seed 1 is LAMMPS's start);
#   5. `vibrobed plot` draws Figs. 1-3 of both.
# Usage: validation/soft-sphere/run.sh [OUT]   (default out/soft-sphere; needs `lmp`, Debian's lammps)
# SKIP_LAMMPS=1 reuses OUT/lammps/trajectory.lammpstrj from an earlier run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-out/soft-sphere}
vibrobed=${VIBROBED:-target/release/vibrobed}
transient=${TRANSIENT:-10}
cycles=${CYCLES:-40}
shorten=(--set run.transient_cycles=$transient --set run.cycles=$cycles)
mkdir -p "$out/lammps"

if [ "${SKIP_LAMMPS:-0}" != 1 ]; then
  "$vibrobed" run --set run.transient_cycles=0 --set run.cycles=1 --set output.trajectory_to_cycle=0 \
    --out "$out/start" --force > /dev/null
  python3 "$here/initial.py" "$out/start/trajectory.xyz" "$out/lammps/initial.data"
  start=$(date +%s.%N)
  (cd "$out/lammps" && lmp -in "$here/in.fig1" -var transient "$transient" -var cycles "$cycles" \
     -var initial initial.data > lammps.log)
  echo "LAMMPS: $(echo "$(date +%s.%N) - $start" | bc) s wall for $transient + $cycles cycles"
fi

# in.fig1's clock starts a quarter period before the scene's (see its walls).
"$vibrobed" analyze "$out/lammps/trajectory.lammpstrj" --scene "$here/../../scenarios/huang-fig1.ron" \
  "${shorten[@]}" --time-origin 0.0125 --out "$out/analyze" --force
for seed in 1 2 3; do
  "$vibrobed" run "${shorten[@]}" --set seed=$seed --out "$out/event-seed-$seed" --force
done
"$vibrobed" plot "$out/event-seed-1" "$out/analyze" --out "$out/figures"
