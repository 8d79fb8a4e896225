#!/usr/bin/env bash
# test_faultsim.sh — make test-faultsim: the fault grader on a netlist whose answer is
# counted by hand (tests/fault/README), its canaries, its bad inputs, and the
# cross-check of every one of its fault classes against Icarus (docs/fault.md).
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
FS=${FS:-$BIN/semiframe-faultsim-san}
T=tests/fault/tiny
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# 1. the hand count: 254 faults (22 on the logic, 150 on unused inputs, 82 on the 41
# outputs tied to 0), 4 merged by the AND / OR equivalences -> 250 classes; 150
# unobservable + 41 tied SA0 proven untestable; of the 59 others all but
# {a->g1.A sa0 = b sa0 = n1 sa0} and {b sa1} (n2 = a | a&b = a) detected: 57
out=$("$FS" --netlist $T/netlist.json --out "$tmp" --list "$tmp/list.tsv" $T 2>&1); rc=$?
want="6 cycles, 254 faults, 250 classes, 191 untestable, 57 of 59 detected (96.61%; 0 by the power-up split), 2 undetected"
if [[ $rc == 0 && $out == *"$want"* && $out == *"0 mismatches"* ]]; then
  pass faultsim-tiny-count "$want (the hand count)"
else
  fail faultsim-tiny-count "expected '$want', got: $out"
fi
und=$(awk -F'\t' '$3 == "undetected" { print $6 }' "$tmp/tiny.faults" | sort | tr '\n' ';')
check faultsim-tiny-undetectable "$([[ $und == 'a -> g1.A sa0;b sa1;' ]]; echo $?)" \
  "the undetected classes are exactly the two undetectable ones (got: $und)"
# detection cycles: q = a of the cycle before, stat_sat = q ^ c (tests/fault/tiny/in.hex)
cyc=$(awk -F'\t' '{ c[$6] = $4 } END { printf "%s %s %s %s %s", c["a sa0"], c["a sa1"], c["y sa1"], c["a -> g1.A sa1"], c["n2 sa0"] }' "$tmp/tiny.faults")
check faultsim-tiny-cycles "$([[ $cyc == '1 2 5 2 1' ]]; echo $?)" \
  "first detecting cycles of a sa0, a sa1, y sa1, a->g1.A sa1, n2 sa0: $cyc (expected 1 2 5 2 1)"
unobs=$(grep -c 'no path to an output' "$tmp/tiny.faults"); tied=$(grep -c 'tied to that constant' "$tmp/tiny.faults")
check faultsim-tiny-untestable "$([[ $unobs == 150 && $tied == 41 ]]; echo $?)" \
  "proven untestable: $unobs unobservable (75 unused input bits x 2), $tied tied outputs stuck at their constant"

# 2. canaries
# a fault at a chip output is detected: y (drives stat_sat) and the output branch of q
o=$(awk -F'\t' '$6 == "y sa0" || $6 == "y sa1" || $6 ~ /^q -> output/ { print $3 }' "$tmp/tiny.faults" | sort -u)
check faultsim-output-fault "$([[ $o == detected ]]; echo $?)" "faults on the nets driving outputs (y sa0/sa1, q -> m_axis_tdata[0]) are detected"
# a set whose expected outputs are all x grades 0 %
mkdir -p "$tmp/allx" && cp $T/meta.txt $T/in.hex "$tmp/allx/"
sed '/^\/\//!s/[0-9a-f]/x/g' $T/exp.hex >"$tmp/allx/exp.hex"
out=$("$FS" --netlist $T/netlist.json "$tmp/allx" 2>&1)
check faultsim-allx-zero "$([[ $out == *" 0 of 59 detected (0.00%;"* && $out == *"0 bits compared"* ]]; echo $?)" "every expected output x: ${out#*: }"
# the good machine must reproduce exp.hex: one flipped expected bit (cycle 1 stat_sat) fails
mkdir -p "$tmp/flip" && cp $T/meta.txt $T/in.hex "$tmp/flip/"
awk '/^\/\// { print; next } ++k == 2 { $0 = substr($0, 1, 4) "0" substr($0, 6) } { print }' $T/exp.hex >"$tmp/flip/exp.hex"
out=$("$FS" --netlist $T/netlist.json "$tmp/flip" 2>&1); rc=$?
check faultsim-good-mismatch "$([[ $rc == 1 && $out == *"does not reproduce exp.hex"*"cycle 1: stat_sat"* ]]; echo $?)" \
  "one flipped expected bit: exit $rc, $(grep -o 'semiframe faultsim: .*' <<<"$out" | head -1)"
# threads change nothing
"$FS" --netlist $T/netlist.json --threads 3 --out "$tmp/t3" $T >/dev/null 2>&1 || mkdir -p "$tmp/t3"
mkdir -p "$tmp/t3" && "$FS" --netlist $T/netlist.json --threads 3 --out "$tmp/t3" $T >/dev/null 2>&1
check faultsim-threads "$(cmp -s "$tmp/tiny.faults" "$tmp/t3/tiny.faults"; echo $?)" "--threads 3 gives the same fault-by-fault result"
# --faults: a subset graded alone gives the same verdicts
printf '112\n113\n243\n' >"$tmp/sub.txt"; mkdir -p "$tmp/sub"
"$FS" --netlist $T/netlist.json --faults "$tmp/sub.txt" --out "$tmp/sub" $T >/dev/null 2>&1
s=$(awk -F'\t' '$1 == 112 || $1 == 113 || $1 == 243 { printf "%s ", $3 }' "$tmp/sub/tiny.faults")
check faultsim-subset "$([[ $s == 'undetected detected detected ' ]]; echo $?)" "--faults 112 113 243: $s"

# 3. bad inputs: one line naming the input, exit 1
sed 's/"\$_XOR_"/"$_FOO_"/' $T/netlist.json >"$tmp/badcell.json"
out=$("$FS" --netlist "$tmp/badcell.json" $T 2>&1); rc=$?
check faultsim-bad-cell "$([[ $rc == 1 && $(wc -l <<<"$out") == 1 && $out == *badcell.json*'$_FOO_'* ]]; echo $?)" "an unknown cell type: $out"
sed 's/"stat_sat"/"stat_sax"/' $T/netlist.json >"$tmp/badport.json"
out=$("$FS" --netlist "$tmp/badport.json" $T 2>&1); rc=$?
check faultsim-bad-port "$([[ $rc == 1 && $(wc -l <<<"$out") == 1 && $out == *stat_sat* ]]; echo $?)" "a set field the netlist lacks: $out"
head -c 300 $T/netlist.json >"$tmp/cut.json"
out=$("$FS" --netlist "$tmp/cut.json" $T 2>&1); rc=$?
check faultsim-bad-json "$([[ $rc == 1 && $(wc -l <<<"$out") == 1 && $out == *cut.json* ]]; echo $?)" "a truncated netlist: $out"

# 4. every class of the tiny netlist cross-checked serially in Icarus
if command -v yosys >/dev/null && command -v iverilog >/dev/null; then
  scripts/fault/xcheck.sh "$BIN/semiframe-faultsim" $T/netlist.json $T 250 1 "$tmp/xc" 2 | sed 's/^/    /; s/^    \(PASS\|FAIL\)/\1/'
  r=$(cat "$tmp/xc/xcheck.sum" 2>/dev/null)
  check faultsim-xcheck-all "$([[ $r == 'xcheck 250 57 0 '* ]]; echo $?)" "all 250 classes replayed in Icarus with the fault switched on: ${r:-no result}"
fi
finish
