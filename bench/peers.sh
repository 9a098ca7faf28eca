#!/bin/bash
# LIGGGHTS and cemdem on the same packing, one right after the other, with 1
# and 2 threads (cemdem, OpenMP) / processes (LIGGGHTS, MPI), repeated; prints
# the medians as a table. The LIGGGHTS input and run parameters are those of
# ../shared/bench/peers/ (README.md, bench.liggghts); only the timed loop
# counts (LIGGGHTS' second 'Loop time', cemdem's timed steps), both after 100
# untimed warm-up steps from the same state. The 1-thread runs of both codes
# are pinned to the same core (taskset, util-linux): the two virtual cores of
# a shared machine can differ by 20 % in speed, which is otherwise a coin
# toss per run.
#
# usage: bench/peers.sh [--packing FILE] [--steps N] [--reps R] [--cemdem "CMD"]
#   --packing  LAMMPS data file, .xz allowed (default: the standard 50k packing)
#   --steps    timed steps of each run (default 2000)
#   --reps     repetitions of the whole sequence (default 3)
#   --cemdem   the benchmark command (default: build/apps/cemdem bench, else
#              build/bench/cemdem-bench)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
peers=$(cd "$root/../shared/bench/peers" 2>/dev/null && pwd || true)
packing="${peers:+$peers/packing_50k.lmpdata.xz}"
steps=2000
reps=3
cemdem=""
while [ $# -gt 0 ]; do
  case "$1" in
    --packing) packing="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --cemdem) cemdem="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "peers.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$packing" ] && [ -f "$packing" ] || { echo "peers.sh: packing '$packing' not found" >&2; exit 2; }
[ -n "$peers" ] && [ -f "$peers/bench.liggghts" ] || { echo "peers.sh: ../shared/bench/peers/bench.liggghts not found" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "peers.sh: liggghts not installed (apt-get install liggghts)" >&2; exit 2; }
if [ -z "$cemdem" ]; then
  if [ -x "$root/build/apps/cemdem" ]; then cemdem="$root/build/apps/cemdem bench"
  elif [ -x "$root/build/bench/cemdem-bench" ]; then cemdem="$root/build/bench/cemdem-bench"
  else echo "peers.sh: no cemdem build found; pass --cemdem" >&2; exit 2; fi
fi

work=$(mktemp -d /tmp/peers.XXXXXX)
trap 'rm -rf "$work"' EXIT
data="$work/packing.lmpdata"
case "$packing" in
  *.xz) xz -dc "$packing" > "$data" ;;
  *) cp "$packing" "$data" ;;
esac
natoms=$(awk '$2 == "atoms" { print $1; exit }' "$data")
mpi_root=""
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"
[ "$(id -u)" = 0 ] && mpi_root="--allow-run-as-root"

run_liggghts() { # threads rep -> "ps/s z"
  local np=$1 log="$work/lig_$1_$2.log"
  (cd "$work" && if [ "$np" = 1 ]; then
       OMP_NUM_THREADS=1 $pin liggghts -in "$peers/bench.liggghts" -var data "$data" -var nsteps "$steps" -log "$log" > /dev/null
     else
       OMP_NUM_THREADS=1 mpirun $mpi_root -np "$np" liggghts -in "$peers/bench.liggghts" -var data "$data" -var nsteps "$steps" -log "$log" > /dev/null
     fi)
  local t z
  t=$(grep "Loop time of" "$log" | sed -n 2p | awk '{print $4}')
  z=$(grep "^PEERBENCH_Z" "$log" | awk '{print $2}')
  python3 -c "print('%.6g %.4f' % ($natoms * $steps / $t, $z))"
}

run_cemdem() { # threads -> "ps/s z hash"
  local line
  local p=""
  [ "$1" = 1 ] && p="$pin"
  line=$($p $cemdem --packing "$packing" --steps "$steps" --threads "$1" | grep '^BENCH')
  echo "$line" | sed 's/.*particle_steps_per_s=\([^ ]*\).*contacts_per_particle=\([^ ]*\).*hash=\([^ ]*\).*/\1 \2 \3/'
}

echo "packing $packing ($natoms spheres), $steps timed steps, $reps repetitions"
echo "cemdem: $cemdem"
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "1-thread runs pinned: ${pin:-no (taskset not found)}"
results="$work/results"
: > "$results"
for r in $(seq "$reps"); do
  for t in 1 2; do
    l=$(run_liggghts "$t" "$r"); echo "LIGGGHTS $t $l" >> "$results"; echo "  rep $r LIGGGHTS $t: $l"
    c=$(run_cemdem "$t"); echo "cemdem $t $c" >> "$results"; echo "  rep $r cemdem   $t: $c"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$results" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
med = {}
print()
print("| code | threads/processes | particle-steps/s (median) | runs | contacts/particle |")
print("|---|---|---|---|---|")
for code in ("LIGGGHTS", "cemdem"):
    for t in ("1", "2"):
        v = [float(r[2]) for r in rows if r[0] == code and r[1] == t]
        z = [float(r[3]) for r in rows if r[0] == code and r[1] == t]
        if not v:
            continue
        med[code, t] = st.median(v)
        print("| %s | %s | %.3g | %s | %.3f |" % (code, t, med[code, t],
              ", ".join("%.3g" % x for x in v), st.median(z)))
print()
for t in ("1", "2"):
    if ("cemdem", t) in med and ("LIGGGHTS", t) in med:
        print("cemdem / LIGGGHTS at %s: %.2f" % (t, med["cemdem", t] / med["LIGGGHTS", t]))
for code in ("cemdem", "LIGGGHTS"):
    if (code, "1") in med and (code, "2") in med:
        print("parallel efficiency at 2, %s: %.0f %%" % (code, 100 * med[code, "2"] / (2 * med[code, "1"])))
hashes = {r[1]: set() for r in rows if r[0] == "cemdem"}
for r in rows:
    if r[0] == "cemdem":
        hashes[r[1]].add(r[4])
allh = set().union(*hashes.values()) if hashes else set()
print("cemdem final state bit-identical for 1 and 2 threads: %s (%s)" %
      ("yes" if len(allh) == 1 else "NO", ", ".join(sorted(allh))))
PY
