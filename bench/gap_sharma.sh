#!/usr/bin/env bash
# Times the diagnosis of the laboratory reference (cases/gap/sharma_lab.csv)
# with every registered effect on the quick campaign, from an empty run cache,
# and prints where the time went (runs per variant, from the run logs).
#
#   bench/gap_sharma.sh [--jobs N] [--output DIR] [--cache DIR] [--effects LIST]
#
# With --cache the runs found there are reused (not timed, then).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
jobs=2
out=$top/out/gap_sharma_bench
cache=
effects=
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) jobs=$2; shift 2 ;;
    --output) out=$2; shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --effects) effects=$2; shift 2 ;;
    *) echo "usage: $0 [--jobs N] [--output DIR] [--cache DIR] [--effects LIST]" >&2; exit 2 ;;
  esac
done
cemdem=${CEMDEM:-$top/build/apps/cemdem}
rm -rf "$out"
start=$(date +%s)
"$cemdem" gap diagnose --reference "$top/cases/gap/sharma_lab.csv" \
  --campaign "$top/cases/gap/campaign_quick.prm" --hold-out observable=vs_beta \
  --jobs "$jobs" --output "$out" ${cache:+--cache "$cache"} ${effects:+--effects "$effects"}
end=$(date +%s)
echo "gap_sharma: wall $((end - start)) s with --jobs $jobs on $(nproc) cores"
# Wall time of each run, by template and lateral boundary, from summary.json.
python3 - "${cache:-$out/runs}" <<'PY'
import json, os, sys, collections
t = collections.defaultdict(lambda: [0, 0.0])
for d in os.listdir(sys.argv[1]):
    s = os.path.join(sys.argv[1], d, "summary.json")
    if not os.path.isfile(s):
        continue
    j = json.load(open(s))
    key = (os.path.basename(j.get("case", "?")), j.get("parameters", {}).get("Triaxial", {}).get("lateral boundary", "?"))
    t[key][0] += 1
    t[key][1] += j.get("wall_time_s", 0.0)
total = sum(v[1] for v in t.values())
print("| template | lateral boundary | runs | run wall time [s] | share |")
print("|---|---|---|---|---|")
for k, v in sorted(t.items(), key=lambda kv: -kv[1][1]):
    print(f"| {k[0]} | {k[1]} | {v[0]} | {v[1]:.0f} | {100 * v[1] / total:.1f} % |")
PY
