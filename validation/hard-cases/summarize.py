"""Summarises the runs of stress.sh: runs.csv (one row per run) and table.md (one row per scene).
Usage: python3 summarize.py OUT_DIR HERE_DIR"""
import csv, json, os, sys, collections
out, here = sys.argv[1], sys.argv[2]
codes = {}
with open(os.path.join(out, "codes.csv")) as f:
    for line in f:
        # The class may hold commas: the last three fields are the label, the seed and the code.
        *cls, label, seed, code = line.strip().split(",")
        codes[(label, seed)] = (",".join(cls), int(code))
KINDS = ["completed", "pinned", "stalled", "crawling", "event budget", "inelastic collapse"]


def kind(stopped):
    """The kind of a `stopped` text; `interrupted` is the time limit's SIGTERM."""
    if stopped == "interrupted":
        return "time limit"
    return next((k for k in KINDS if k in stopped), stopped[:60])


rows = []
for (label, seed), (cls, code) in sorted(codes.items()):
    path = os.path.join(out, f"{label}-s{seed}", "summary.json")
    s = json.load(open(path)) if os.path.exists(path) else None
    if s is None:
        err = open(os.path.join(out, f"{label}-s{seed}.err")).read().strip().splitlines()
        stop = "time limit" if code == 124 else (err[-1][:120] if err else f"exit {code}")
        rows.append(dict(cls=cls, label=label, seed=seed, code=code, stop=stop))
        continue
    cycles = s["simulated_time_s"] / (1.0 / 20.0) if "gas" not in label else s["simulated_time_s"]
    col = s["collisions"]
    # Collisions the regularisation altered: made elastic by TC, or contacts given an impulse
    # when a cluster was settled at once.
    collapse = s.get("collapse") or {}
    tc = collapse.get("tc_collisions", 0) + collapse.get("cluster_impulses", 0)
    # Cut by the time limit (exit 124), then run to its end by resume-cut.sh.
    stop = kind(s["stopped"])
    stop = "completed after resume" if code == 124 and stop == "completed" else stop
    rows.append(dict(cls=cls, label=label, seed=seed, code=code, stop=stop,
                     wall=s["wall_time_s"], events=s["events"]["total"], cycles=cycles,
                     tc=tc / col if col else 0.0, pressed=s["events"].get("pressed", 0) / col if col else 0.0, episodes=collapse.get("episodes", 0),
                     overlap=s["max_overlap_d"], ledger=s["energy"]["ledger_error_rel"]))
with open(os.path.join(here, "runs.csv"), "w") as f:
    keys = ["cls", "label", "seed", "code", "stop", "wall", "events", "cycles", "tc", "pressed", "episodes", "overlap", "ledger"]
    w = csv.DictWriter(f, keys)
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in keys})
by = collections.OrderedDict()
for r in rows:
    by.setdefault(r["label"], []).append(r)
lines = ["| scene | runs: how they ended | wall s (max) | events per cycle (max) | regularised fraction (max) | pressed fraction (max) | episodes (max) | overlap d (max) | ledger (max) |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for label, rs in by.items():
    ends = collections.Counter(r["stop"] for r in rs)
    done = [r for r in rs if "wall" in r]
    mx = lambda k, fmt: (fmt % max(r[k] for r in done)) if done else "–"
    per_cycle = (f"{max(r['events'] / r['cycles'] for r in done if r['cycles'] > 0):.3g}" if done and any(r['cycles'] > 0 for r in done) else "–")
    lines.append(f"| {label} | {', '.join(f'{n}× {k}' for k, n in ends.items())} | {mx('wall', '%.1f')} | {per_cycle} | "
                 f"{mx('tc', '%.2g')} | {mx('pressed', '%.2g')} | {mx('episodes', '%d')} | {mx('overlap', '%.1e')} | {mx('ledger', '%.1e')} |")
open(os.path.join(here, "table.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
