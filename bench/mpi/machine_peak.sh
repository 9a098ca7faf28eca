#!/bin/bash
# The machine's peak memory while a command runs: MemTotal - MemAvailable
# (/proc/meminfo) sampled every 0.2 s, less its value before the command
# started, in MB. What the ranks of one machine hold at once, which the
# ranks' own peaks (VmHWM, /usr/bin/time -v) do not add up to when they
# peak at different times (bench/RESULTS.md, session 27).
#
# usage: machine_peak.sh COMMAND [ARGS...]   (e.g. mpirun -np 4 cemdem run CASE.prm)
used() { awk '/MemTotal/ {t = $2} /MemAvailable/ {a = $2} END {print t - a}' /proc/meminfo; }
base=$(used)
"$@" &
pid=$!
peak=$base
while kill -0 "$pid" 2>/dev/null; do
  u=$(used)
  [ "$u" -gt "$peak" ] && peak=$u
  sleep 0.2
done
wait "$pid"
status=$?
echo "machine peak over the baseline: $(((peak - base) / 1024)) MB" >&2
exit $status
