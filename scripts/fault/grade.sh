#!/usr/bin/env bash
# grade.sh — make faultsim: every chip vector set of make vectors graded on the gate
# netlist, the sampled cross-check, the Icarus gate-level replay of the topped-up set,
# and the report in docs/vectors.md, "Fault coverage" (docs/fault.md).
#
#   scripts/fault/grade.sh FAULTSIM NET.json VEC_OUT WORK
#
# Environment: FAULT_JOBS (threads and parallel replays, 2), FAULT_XCHECK (faults in
# the cross-check sample, 200; 0 = none), FAULT_XCHECK_CYCLES (the sample's set is the
# production set cut to its first N cycles, 600), FAULT_REPORT (1: rewrite the report).
set -uo pipefail
fs=$1 net=$2 vec=$3 work=$4
jobs=${FAULT_JOBS:-2} nx=${FAULT_XCHECK:-200} xc=${FAULT_XCHECK_CYCLES:-600}
. "$(dirname "$0")/../lib.sh"
mkdir -p "$work"
# the production set first, then the combined set it extends, then the others (a
# set's files are written as soon as it is graded)
sets=()
for d in "$vec"/prod_* "$vec"/all_* "$vec"/*/; do
  d=${d%/}; b=$(basename "$d")
  [[ -f $d/meta.txt && $b != flipped && $b != *.flipped && $b != *.inputs ]] || continue
  [[ " ${sets[*]} " == *" $d "* ]] && continue
  sets+=("$d")
done
((${#sets[@]})) || { fail faultsim "no vector sets in $vec (make vectors)"; finish; }
log=$work/faultsim.log
if "$fs" --netlist "$net" --threads "$jobs" --out "$work" "${sets[@]}" >"$log" 2>&1; then
  pass faultsim-good "the netlist reproduces every compared bit of every chip set"
else
  fail faultsim-good "$(grep 'semiframe faultsim' "$log" | head -3)"
fi
grep -v '^semiframe faultsim' "$log"
prod=$vec/prod_w16r1
[[ -d $prod ]] || prod=$vec/all_w16r1
if ((nx > 0)); then
  scripts/fault/cut_set.sh "$prod" "$work/xcheck_set" "$xc" &&
    scripts/fault/xcheck.sh "$fs" "$net" "$work/xcheck_set" "$nx" 14 "$work/xcheck" "$jobs"
  fails=$((fails + $?))
fi
if [[ -d $vec/prod_w16r1 ]]; then
  # the topped-up set on the gate-level netlist in Icarus (the good machine, no selector)
  printf '# none\n' >"$work/none.txt"
  yosys -q -p "read_json $net; write_verilog -noattr $work/gates.tmp.v" >/dev/null 2>&1
  { echo '`timescale 1ns / 1ps'; cat "$work/gates.tmp.v"; } >"$work/gates.v"; rm -f "$work/gates.tmp.v"
  iverilog -g2005 -DSF_GATE_LEVEL -o "$work/gate_replay.vvp" tb/icarus/replay_tb.v "$work/gates.v" &&
    r=$(vvp -n "$work/gate_replay.vvp" +vec="$vec/prod_w16r1" +name="fault-gate-replay prod_w16r1" | grep -E '^(PASS|FAIL)')
  echo "${r:-FAIL fault-gate-replay prod_w16r1: no result}" | tee "$work/gate_replay.txt"
  [[ ${r:-} == PASS* ]] || fails=$((fails + 1))
fi
if [[ ${FAULT_REPORT:-1} == 1 ]]; then
  scripts/fault/report.sh "$work" "$net" docs/vectors.md docs/img/fault_coverage.png && pass fault-report "docs/vectors.md \"Fault coverage\" and docs/img/fault_coverage.png regenerated"
fi
finish
