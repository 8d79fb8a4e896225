#!/usr/bin/env bash
# test_tree_lint.sh — every generated tree netlist is clean Verilog-2005: verilator
# --lint-only -Wall and iverilog -g2005 -Wall, over the chip RTL in rtl/, for trees
# of 1 to 64 leaves (full and culled), each at one of W = 8, 16, 24 in turn (W is only
# a parameter of the netlist: every W of every topology is also Verilated by
# tests/test_tree_sim.sh with -Wall).
set -uo pipefail
BUILD=${BUILD:-build}
BIN=${BIN:-$BUILD/bin}
treegen=$BIN/semiframe-treegen
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0 i=0
for spec in "1x1x1 all" "2x1x1 all" "3x1x1 all" "2x2x2 11110111" "3x3x3 all" "2x3x5 all" "4x4x4 all" \
            "8x4x2 all" "4x4x4 1000000000000001000000000000000000000000000000000000000000000001"; do
  read -r grid keep <<<"$spec"
  ws=(8 16 24)
  for w in ${ws[$((i++ % 3))]}; do
    d=$tmp/$grid-$w
    mkdir -p "$d"
    "$treegen" --grid "$grid" --keep "$keep" --w "$w" --out "$d/sf_tree.v" || { echo "FAIL tree lint $grid W=$w: treegen failed"; fails=$((fails + 1)); continue; }
    vl=$(verilator --lint-only -Wall -Irtl --top-module sf_tree "$d/sf_tree.v" 2>&1)
    vr=$?
    iv=$(iverilog -g2005 -Wall -Irtl -y rtl -s sf_tree -o "$d/a.vvp" "$d/sf_tree.v" 2>&1)
    ir=$?
    name="$grid${keep/all/}"
    [[ $keep != all ]] && name="$grid culled"
    if ((vr == 0 && ir == 0)) && [[ -z $vl && -z $iv ]]; then
      echo "PASS tree lint $name W=$w: verilator -Wall and iverilog -g2005 -Wall clean"
    else
      echo "FAIL tree lint $name W=$w: verilator rc $vr, iverilog rc $ir: $(head -5 <<<"$vl$iv")"
      fails=$((fails + 1))
    fi
  done
done
((fails == 0))
