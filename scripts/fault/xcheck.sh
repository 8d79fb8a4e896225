#!/usr/bin/env bash
# xcheck.sh — the fault grader checked fault by fault against an independent serial
# simulation (docs/fault.md, "Cross-check").
#
#   scripts/fault/xcheck.sh FAULTSIM NET.json SET N SEED WORK [JOBS]
#
# N fault classes drawn at random (seed SEED) from NET.json's collapsed list (the
# proven-untestable ones included) are graded on SET by FAULTSIM (three-valued, without
# the power-up case split, which Icarus's X power-up cannot replay); then the same faults
# are injected into the netlist (faultsim --inject: a selector mux at each site), Yosys
# writes the netlist as Verilog (write_verilog), and Icarus replays SET on it with the
# chip replay bench (tb/icarus/replay_tb.v -DSF_GATE_LEVEL), once per fault with that
# fault switched on, stopping at the first definite mismatch (+definite: a compared
# output 0/1 that differs from exp.hex). With no fault on, the replay must pass (the
# netlist reproduces every expected output: the gate-level replay of the set).
# Detected by faultsim must equal a definite mismatch in Icarus, for every fault; an
# X reaching a compared output (faultsim "x", Icarus a mismatch that is not definite)
# is reported too. JOBS replays at a time (default 2). PASS/FAIL lines (scripts/lib.sh).
set -uo pipefail
fs=$1 net=$2 set=$3 N=$4 seed=$5 work=$6 jobs=${7:-2}
. "$(dirname "$0")/../lib.sh"
mkdir -p "$work"
name=$(basename "$set")
"$fs" --netlist "$net" --list "$work/list.tsv" >/dev/null || { fail "fault-xcheck $name" "faultsim --list failed"; finish; }
# representatives: fault == class
awk -F'\t' -v n="$N" -v seed="$seed" '!/^#/ && $1 == $2 { c[k++] = $1 }
  END { srand(seed); for (i = 0; i < k && i < n; i++) { j = i + int(rand() * (k - i)); t = c[i]; c[i] = c[j]; c[j] = t; print c[i] } }' \
  "$work/list.tsv" >"$work/sample.txt"
ns=$(wc -l <"$work/sample.txt")
if ! "$fs" --netlist "$net" --faults "$work/sample.txt" --out "$work" --no-progress --no-split "$set" >"$work/grade.log" 2>&1; then
  fail "fault-xcheck $name" "faultsim on the sample failed: $(tail -1 "$work/grade.log")"; finish
fi
"$fs" --netlist "$net" --faults "$work/sample.txt" --inject "$work/inj.json" || { fail "fault-xcheck $name" "faultsim --inject failed"; finish; }
if ! yosys -q -p "read_json $work/inj.json; write_verilog -noattr $work/gates.tmp.v" >"$work/yosys.log" 2>&1; then
  fail "fault-xcheck $name" "yosys write_verilog failed ($work/yosys.log)"; finish
fi
{ echo '`timescale 1ns / 1ps'; cat "$work/gates.tmp.v"; } >"$work/gates.v" && rm -f "$work/gates.tmp.v"
P=()
for k in W ROUND MUL_LEVELS OUT_DEPTH TAG_W PASS_W; do P+=(-P "replay_tb.$k=$(awk -v k=$k '$1 == k { print $2 }' "$set/meta.txt")"); done
log=$(iverilog -g2005 "${P[@]}" -DSF_GATE_LEVEL -DSF_FAULT_SEL="$ns" -o "$work/tb.vvp" tb/icarus/replay_tb.v "$work/gates.v" 2>&1)
[[ $? == 0 ]] || { fail "fault-xcheck $name" "iverilog: $log"; finish; }
good=$(vvp -n "$work/tb.vvp" +vec="$set" +name="gate-replay $name" | grep -E '^(PASS|FAIL)')
# (the bench fails a set without output beats; here only the mismatches count then)
if [[ $good == PASS* || ($good == *" 0 mismatches" && $(awk '$1 == "BEATS_OUT" { print $2 }' "$set/meta.txt") == 0) ]]; then
  pass "fault-gate-replay $name" "the gate-level netlist (Yosys write_verilog, Icarus) reproduces every expected output: ${good#*: }"
else
  fail "fault-gate-replay $name" "$good"
fi
# one replay per fault, JOBS at a time: "k definite|x|pass"
seq 0 $((ns - 1)) | xargs -P "$jobs" -I{} sh -c \
  'r=$(vvp -n "$1" +vec="$2" +fault={} +definite | grep -E "^(PASS|FAIL)"); case $r in *definite*) echo "{} definite";; *" 0 mismatches") echo "{} pass";; *) echo "{} x";; esac' \
  _ "$work/tb.vvp" "$set" | sort -n >"$work/icarus.txt"
# faultsim's verdicts of the sampled classes, in sample order
awk -F'\t' 'NR == FNR { if (!/^#/) st[$1] = $3; next } { print FNR - 1, $1, st[$1] }' "$work/$name.faults" "$work/sample.txt" >"$work/faultsim.txt"
res=$(join "$work/faultsim.txt" "$work/icarus.txt" | awk '
  { fd = ($3 == "detected"); id = ($4 == "definite"); n++
    if (fd) d++; if (fd != id) { bad++; if (bad <= 5) printf "fault %s: faultsim %s, Icarus %s; ", $2, $3, $4 }
    if ($3 == "x") fx++; if ($4 == "x") ix++; if ($3 == "x" && $4 == "x") bx++; if ($3 == "untestable") u++ }
  END { printf "|%d %d %d %d %d %d %d\n", n, d, bad + 0, fx + 0, ix + 0, bx + 0, u + 0 }')
read -r n d bad fx ix bx u <<<"${res##*|}"
cp "$work/faultsim.txt" "$work/xcheck.faultsim" 2>/dev/null
msg="$n sampled fault classes of $name ($u proven untestable), $d detected by faultsim"
if [[ $n == "$ns" && $bad == 0 && $n -gt 0 ]]; then
  pass "fault-xcheck $name" "$msg: Icarus agrees on every one (definite mismatch iff detected); X at an output: faultsim $fx, Icarus $ix, both $bx"
else
  fail "fault-xcheck $name" "$msg, $bad disagree (of $n replayed): ${res%|*}"
fi
echo "xcheck $n $d $bad $fx $ix $bx $u" >"$work/xcheck.sum"
finish
