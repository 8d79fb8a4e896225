#!/usr/bin/env bash
# bench.sh — make bench-faultsim: fault simulation speed (docs/fault.md, "Speed").
#
#   scripts/fault/bench.sh FAULTSIM NET.json VEC_OUT
#
# 1. faults x cycles per second: the first BENCH_CYCLES (2000) cycles of the production
#    set, every fault class, one thread, BENCH_RUNS (3) runs: the median of
#    (fault classes x cycles simulated, a dropped fault counted until its drop) / CPU
#    seconds, and of gate evaluations (words of 64 machines) per CPU second;
# 2. the wall time of grading the whole production set with every fault class on
#    FAULT_JOBS (2) threads, once, and its CPU time.
# The machine is shared: CPU seconds (getrusage of the child) are the rate's basis.
set -uo pipefail
fs=$1 net=$2 vec=$3
runs=${BENCH_RUNS:-3} cyc=${BENCH_CYCLES:-2000} jobs=${FAULT_JOBS:-2}
. "$(dirname "$0")/../lib.sh"
prod=$vec/prod_w16r1
[[ -d $prod ]] || prod=$vec/all_w16r1
work=${BUILD:-build}/fault/bench
mkdir -p "$work"
scripts/fault/cut_set.sh "$prod" "$work/cut" "$cyc" || { fail bench-faultsim "cut_set failed"; finish; }
rates=() evr=()
for ((i = 0; i < runs; i++)); do
  /usr/bin/time -f '%U %S %e' -o "$work/time.txt" "$fs" --netlist "$net" --no-split --out "$work" "$work/cut" >/dev/null 2>&1 ||
    { fail bench-faultsim "faultsim failed"; finish; }
  read -r u s e <"$work/time.txt"
  fc=$(awk '$1 == "fault_cycles" { print $2 }' "$work/cut.summary") ge=$(awk '$1 == "gate_evals" { print $2 }' "$work/cut.summary")
  rates+=("$(awk -v f="$fc" -v u="$u" -v s="$s" 'BEGIN { printf "%.0f", f / (u + s) }')")
  evr+=("$(awk -v f="$ge" -v u="$u" -v s="$s" 'BEGIN { printf "%.0f", f / (u + s) }')")
done
med() { printf '%s\n' "$@" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
r=$(med "${rates[@]}") g=$(med "${evr[@]}")
echo "bench-faultsim: $(basename "$prod") first $cyc cycles, $(awk '$1 == "graded" { print $2 }' "$work/cut.summary") classes, 1 thread, median of $runs: $r fault-cycles per CPU second, $g gate-word evaluations per CPU second (runs: ${rates[*]})"
/usr/bin/time -f '%U %S %e' -o "$work/time.txt" "$fs" --netlist "$net" --threads "$jobs" --out "$work" "$prod" >"$work/full.log" 2>&1 ||
  { fail bench-faultsim "faultsim on $prod failed"; finish; }
read -r u s e <"$work/time.txt"
echo "bench-faultsim: $(basename "$prod") whole ($(awk '$1 == "cycles" { print $2 }' "$work/$(basename "$prod").summary") cycles), every class, $jobs threads: ${e} s wall, $(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.0f", u + s }') s CPU"
pass bench-faultsim "figures above"
finish
