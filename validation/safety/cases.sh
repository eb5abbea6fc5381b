#!/usr/bin/env bash
# Replays, with the release binary, each case of issue 10 (data destroyed, crashes, runs that lie
# or hang, interruption) in a scratch directory with canary files, and prints per case the
# command, the exit code and the first line of stderr. Output: validation/safety/cases.txt.
# Usage: bash validation/safety/cases.sh   (after `cargo build --release`)
set -uo pipefail
cd "$(dirname "$0")/../.."
REPO="$PWD"
BIN="$REPO/target/release/vibrobed"
OUT="$PWD/validation/safety/cases.txt"
SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT
mkdir -p "$SCRATCH/work/cdir"
cd "$SCRATCH/work"
for d in "$SCRATCH" "$SCRATCH/work" "$SCRATCH/work/cdir"; do echo canary > "$d/canary.txt"; done
TINY=(--set disks.count=60 --set run.transient_cycles=0 --set run.cycles=1 --set container.width_d=40)

case_() {
  local label="$1"; shift
  local err code
  err="$(timeout 120 "$@" 2>&1 >/dev/null)"; code=$?
  local canaries=ok
  for d in "$SCRATCH" "$SCRATCH/work" "$SCRATCH/work/cdir"; do [[ -f "$d/canary.txt" ]] || canaries=LOST; done
  printf '%s\n  $ %s\n  exit %s, canaries %s: %s\n' "$label" "${*/#$BIN/vibrobed}" "$code" "$canaries" \
    "$(printf '%s' "$err" | grep -v '^$' | head -1 | cut -c1-220)"
}

scene() { # a scene file with one field replaced: scene NAME 'SED-EXPRESSION'
  sed "$2" "$REPO/scenarios/huang-fig1.ron" > "$SCRATCH/$1.ron"; echo "$SCRATCH/$1.ron"
}

{
echo "# Issue 10 cases, replayed $(date -u +%F) with $("$BIN" --version)"
echo "## Data destroyed or written where it does not belong"
case_ "name=.. (no --force)" "$BIN" run "${TINY[@]}" --set 'name=..'
case_ "--out nonexist/.." "$BIN" run "${TINY[@]}" --out nonexist/..
case_ "name=../escape" "$BIN" run "${TINY[@]}" --set 'name=../escape'
case_ "absolute name" "$BIN" run "${TINY[@]}" --set "name=$SCRATCH/abs"
mkdir -p mine && echo precious > mine/thesis.tex
case_ "--out DIR --force, DIR not vibrobed's" "$BIN" run "${TINY[@]}" --out mine --force
echo data > afile
case_ "--out FILE --force" "$BIN" run "${TINY[@]}" --out afile --force
for o in .. . ./ cdir/..; do case_ "--out $o --force" "$BIN" run "${TINY[@]}" --out "$o" --force; done
case_ "validate --out .. --force" "$BIN" validate "${TINY[@]}" --dt 1e-4 --out .. --force
"$BIN" run "${TINY[@]}" --out o >/dev/null 2>&1
case_ "--out o/. --force (o a vibrobed output: replaced)" "$BIN" run "${TINY[@]}" --out o/. --force --set seed=2
echo "  o now holds: $(ls o | tr '\n' ' ')(seed $(grep -o 'seed: [0-9]*' o/scene.ron))"
mkdir -p out && "$BIN" run "${TINY[@]}" --set name=earlier >/dev/null 2>&1
case_ "name=foo/.. with earlier runs in out/" "$BIN" run "${TINY[@]}" --set 'name=foo/..' --force
echo "  out/ still holds: $(ls out)"
case_ "validate --out newdir/.." "$BIN" validate "${TINY[@]}" --dt 1e-4 --out newdir/..
case_ "validate name=x/../../../pdir --force" "$BIN" validate "${TINY[@]}" --dt 1e-4 --set 'name=x/../../../pdir' --force
[[ -f mine/thesis.tex && -f afile ]] && echo "  mine/thesis.tex and afile survive"
echo "## plot"
"$BIN" run "${TINY[@]}" --out p1 >/dev/null 2>&1; cp -r p1 p2
mkdir -p figs && ln -s ../canary.txt figs/fig3-correlation.png
case_ "plot p1 p2 --out figs (a planted link; two runs of one label)" "$BIN" plot p1 p2 --out figs
echo "  canary.txt: $(cat canary.txt); figs holds $(ls figs | wc -l) files: $(ls figs | tr '\n' ' ')"
cp -r p1 cut && head -c -7 p1/fields.csv > cut/fields.csv
case_ "plot of a fields.csv cut mid-value" "$BIN" plot cut --out figs-cut
cp -r p1 arr && echo '[1,2,3]' > arr/summary.json
case_ "plot with summary.json [1,2,3]" "$BIN" plot arr --out figs-arr
cp -r p1 wide && sed -i 's/width_d: 40.0/width_d: 1e9/' wide/scene.ron
case_ "plot with scene.ron width_d 1e9" "$BIN" plot wide --out figs-wide
echo "  figure folders made for bad input: $(ls -d figs-* 2>/dev/null | wc -l)"
echo "## Crashes on values that passed validation"
case_ "frames_per_period 4294967295" "$BIN" check --set sampling.frames_per_period=4294967295
case_ "frequency 1e-9" "$BIN" run "${TINY[@]}" --set drive.frequency_hz=1e-9
case_ "frequency 0.01" "$BIN" check --set drive.frequency_hz=0.01
for b in 1e-5 1e-9 1e-20 1e-300; do case_ "correlation_bin_d $b" "$BIN" check --set statistics.correlation_bin_d=$b; done
case_ "cell_width_d 1e-9" "$BIN" check --set statistics.cell_width_d=1e-9
case_ "cell_height_d 1e-7" "$BIN" check --set statistics.cell_height_d=1e-7
case_ "cell_width_d 1e300" "$BIN" check --set statistics.cell_width_d=1e300
case_ "1e9 disks in a 1e5 d box" "$BIN" check --set disks.count=1000000000 --set container.width_d=1e5 --set container.height_d=1e5
case_ "one disk in a 1e9 d box" "$BIN" check --set disks.count=1 --set container.width_d=1e9
case_ "30 disks in a 30 d x 1e5 d box" "$BIN" check --set disks.count=30 --set container.width_d=30 --set container.height_d=1e5
case_ "run | true (closed stdout)" bash -c "'$BIN' run ${TINY[*]} --out piped | true; exit \${PIPESTATUS[0]}"
echo "## Runs that lie or hang"
for dt in 1e-300 5e-324 1e-12 1e9; do case_ "--scheme step --dt $dt" "$BIN" run "${TINY[@]}" --scheme step --dt $dt --out s; done
case_ "--dt 2e-3 (overlaps warn)" "$BIN" run "${TINY[@]}" --scheme step --dt 2e-3 --out warn
for l in "--dt 1e-4,1e-4" "--dt 1e-4,0.0001" "--dt 1e-4 --seeds 2,2"; do case_ "validate $l" "$BIN" validate "${TINY[@]}" $l --out v; done
case_ "early stop (event budget)" "$BIN" run "${TINY[@]}" --set run.max_events=500 --out budget
case_ "max_events 0" "$BIN" run "${TINY[@]}" --set run.max_events=0 --out zero
case_ "NaN in the file with --set seed=2" "$BIN" check "$(scene nan 's/gamma: 4.0/gamma: NaN/')" --set seed=2
case_ "count: 50.5" "$BIN" check "$(scene frac 's/count: 2500/count: 50.5/')"
"$BIN" run "${TINY[@]}" --out onecycle >/dev/null 2>&1
echo "one-cycle run: onset_cycle = $(grep -o '"onset_cycle": [a-z0-9.]*' onecycle/summary.json)"
echo "## Interruption"
PAPER=(--set run.transient_cycles=2 --set run.cycles=20 --checkpoint-every 1)
"$BIN" run "${PAPER[@]}" --out reference >/dev/null 2>&1
"$BIN" run "${PAPER[@]}" --out long >/dev/null 2>"$SCRATCH/int.err" &
pid=$!; sleep 4; kill -INT $pid; wait $pid; echo "SIGINT after 4 s: exit $?, $(head -c 300 "$SCRATCH/int.err")"
echo "  long/ holds: $(ls -A long | tr '\n' ' ')"
case_ "run into the same place without resume" "$BIN" run "${PAPER[@]}" --out long
"$BIN" resume long >/dev/null 2>&1 &
pid=$!; sleep 2; kill -9 $pid; wait $pid 2>/dev/null
echo "resumed, then SIGKILL after 2 s: left $(ls -A | grep partial) holding $(ls -A .long.partial | tr '\n' ' ')"
case_ "resume long (again)" "$BIN" resume long
for f in reference long; do echo "  $f: $(grep -o '"state_sha256": "[0-9a-f]*"' $f/summary.json), stopped $(grep -o '"stopped": "[a-z ]*"' $f/summary.json)"; done
for f in fields.csv correlation.csv shocks.csv mach_profile.csv onset.csv snapshot.csv scene.ron; do
  cmp -s reference/$f long/$f && echo "  $f identical" || echo "  $f DIFFERS"
done
} | tee "$OUT"
