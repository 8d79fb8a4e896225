#!/usr/bin/env bash
# test_synth.sh — the fast synthesis check of `make test` (well under a minute):
# Yosys generic synthesis of sf_comp at W=8 and W=16 must succeed with no latch and a
# non-empty netlist with flip-flops; and the latch check of syn/sf_synth.sh must be able to
# fail: a deliberately latchy stand-in module has to be rejected.
set -uo pipefail
cd "$(dirname "$0")/.."
out=build/synth-test
rm -rf "$out"; mkdir -p "$out"
. scripts/lib.sh

for w in 8 16; do
  f=$out/generic-W$w-R1.txt
  if syn/sf_synth.sh generic "$w" 1 "$f" >"$out/W$w.log" 2>&1; then
    cells=$(awk -F= '/^cell\./{s+=$2} END{print s+0}' "$f")
    ffs=$(awk -F= '/^cell\.\$_(S?DFF|DFFE|SDFFC?E|DFFSR|ALDFF)/{s+=$2} END{print s+0}' "$f")
    lat=$(awk -F= '/^cell\.\$_DLATCH/{s+=$2} END{print s+0}' "$f")
    if ((cells > 0 && ffs > 0 && lat == 0)); then pass "synth-generic-W$w" "$cells cells, $ffs flip-flops, no latch"
    else fail "synth-generic-W$w" "cells=$cells ffs=$ffs latches=$lat"; fi
  else
    fail "synth-generic-W$w" "$(tail -n 1 "$out/W$w.log")"
  fi
done

# Negative control: the same flow on an sf_comp that infers a latch must fail.
mkdir -p "$out/latch"
cat >"$out/latch/sf_comp.v" <<'V'
module sf_comp #(parameter W = 8, parameter ROUND = 1) (input wire en, input wire [W-1:0] d, output reg [W-1:0] q);
  always @* if (en) q = d;  // no else: a latch
endmodule
V
echo sf_comp.v >"$out/latch/sf_comp.files"
if SF_RTL=$out/latch syn/sf_synth.sh generic 8 1 "$out/latch.txt" >"$out/latch.log" 2>&1; then
  fail "synth-latch-check-fires" "a module with a latch passed the latch check"
elif grep -q 'Assertion failed: selection is not empty' "$out/latch.log"; then
  pass "synth-latch-check-fires" "a latchy module is rejected by the latch check"
else
  fail "synth-latch-check-fires" "failed, but not by the latch check: $(head -n 1 "$out/latch.log")"
fi
finish
