#!/usr/bin/env bash
# test_tree_sim.sh — the RTL chip tree in Verilator against the C model of the tree,
# beat by beat (docs/tree.md, "Tests").
#
# One Verilator build per (topology, W) — the view, front bits and mode are run-time
# inputs, so each build runs the whole sweep (8 octants, 6 axis views, perspective
# eyes outside, inside and on split planes, in volume and Z mode: 46 back-to-back
# frames with the configuration changing at every frame):
#   - under random leaf gaps and root backpressure: every beat equal, none lost,
#     skipped, duplicated or extra, the status flags equal to the model's;
#   - with no stalls: latency = depth x (one chip's latency, measured on the 2-leaf
#     tree) and cycles <= pixels + depth x latency + 2, i.e. 1 pixel per clock;
#   - with a wrong front bit on one chip, a wrong ROUND, a dropped or a duplicated
#     root beat injected into the C side: the same comparison must fail.
# Leaf counts N = 1, 2, 3, 5, 7 (a culled 2x2x2), 8, 64 (4x4x4) at W=16 and 3 at W=8
# (a 64-leaf build is most of this test's time); with SF_TREE_SIM_FULL=1 also 27 (3x3x3)
# and 30 (2x3x5) at W=16 and 30 (2x3x5) and 64 (8x4x2) at W=8; one small tree also with the
# chip's MUL_DSP=1 multiplier (same bits, same latency), and one at W=24 (lanes that
# straddle 32-bit words in the harness's bus packing).
# Every build is --checked: each chip is sf_comp_checked, AXI4-Stream monitors on all
# its ports, so a protocol violation anywhere in a tree stops the run ($fatal) with the
# cycle, instance and signal; 6. shows that it does, for a leaf that drops tvalid
# before its handshake and one that changes tdata under a stall.
set -uo pipefail
BUILD=${BUILD:-build}
BIN=${BIN:-$BUILD/bin}
SF_TEST_PREFIX="tree sim "
. "$(dirname "$0")/../scripts/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# field LINE NAME: the value after NAME in a harness summary line
field() { awk -v k="$2" '{for (i = 1; i < NF; i++) if ($i == k) {print $(i + 1); exit}}' <<<"$1"; }

build() { # build GRID KEEP W [MUL_DSP [extra tree_build.sh options]] -> path of Vtree (empty on failure)
  tb/tree_build.sh --grid "$1" --keep "$2" --w "$3" --round 1 --mul-dsp "${4:-0}" ${5---checked} --quiet 2>"$tmp/build.err" || {
    fail "build $1 keep $2 W=$3" "$(tail -5 "$tmp/build.err")"
    return 1
  }
}

# The latency of one chip, measured where it is alone: the 2-leaf tree, at each W.
declare -A L1
for w in 16 8 24; do
  bin2=$(build 2x1x1 all $w) || exit 1
  line=$("$bin2" --random 16x8 --no-stall --quiet)
  L1[$w]=$(field "$line" latency)
  if [[ ${L1[$w]} =~ ^[0-9]+$ ]] && ((L1[$w] > 0)); then
    pass "chip latency W=$w" "one chip (2-leaf tree): ${L1[$w]} cycles from the leaves' first beat to the root's"
  else
    fail "chip latency W=$w" "could not measure: $line"
    L1[$w]=0
  fi
done

# name grid keep W  (the leaf count follows from grid and keep)
cases=(
  "N1 1x1x1 all 16"
  "N2 2x1x1 all 16"
  "N3 3x1x1 all 16"
  "N3 3x1x1 all 8"
  "N3 3x1x1 all 16 1"
  "N4 2x2x1 all 24"
  "N5 5x1x1 all 16"
  "N7 2x2x2 11110111 16"
  "N8 2x2x2 all 16"
  "N64 4x4x4 all 16"
)
# The other large trees (a Verilator build of a minute or more each): with
# SF_TREE_SIM_FULL=1 (make test-tree-sim-full), not in make test.
if [[ ${SF_TREE_SIM_FULL:-0} == 1 ]]; then
  cases+=("N27 3x3x3 all 16" "N30 2x3x5 all 16" "N30 2x3x5 all 8" "N64 8x4x2 all 8")
fi
for c in "${cases[@]}"; do
  read -r name grid keep w dsp <<<"$c"
  bin=$(build "$grid" "$keep" "$w" "${dsp:-0}") || continue
  key="$name $grid${keep/all/} W=$w"
  [[ $keep != all ]] && key="$name $grid keep $keep W=$w"
  [[ ${dsp:-0} == 1 ]] && key="$key MUL_DSP=1"

  # 1. the sweep under random stalls, two seeds
  for seed in 1 2; do
    line=$("$bin" --sweep --seed "$seed" --stall 0.3 --backpressure 0.3 --quiet 2>"$tmp/err")
    rc=$?
    m=$(field "$line" mismatches) lost=$(field "$line" lost) sk=$(field "$line" skipped)
    dup=$(field "$line" duplicated) ex=$(field "$line" extra) fl=$(field "$line" flags_bad)
    px=$(field "$line" pixels) fr=$(field "$line" frames)
    if ((rc == 0)) && [[ "$m$lost$sk$dup$ex$fl" == 000000 ]] && ((fr >= 40)); then
      pass "$key stalls seed $seed" "$fr frames, $px root beats equal to the C model, none lost/skipped/duplicated/extra, flags equal ($(field "$line" pixels/cycle) px/clk)"
    else
      fail "$key stalls seed $seed" "rc $rc: $line $(head -3 "$tmp/err")"
    fi
  done

  # 2. full rate: every beat equal, 1 pixel per clock, latency = depth x L1
  line=$("$bin" --sweep --no-stall --quiet 2>"$tmp/err")
  rc=$?
  d=$(field "$line" depth) cyc=$(field "$line" cycles) lat=$(field "$line" latency) px=$(field "$line" pixels)
  l1=${L1[$w]}
  limit=$((px + d * l1 + 2))
  if ((rc == 0)) && ((lat == d * l1)) && ((cyc <= limit)); then
    pass "$key full rate" "$px pixels in $cyc cycles <= P + depth x latency + 2 = $limit; latency $lat = depth $d x $l1"
  else
    fail "$key full rate" "rc $rc, cycles $cyc (limit $limit), latency $lat (want $d x $l1): $line"
  fi

  # 3. the comparison can fail: a wrong front bit on the root and on the last chip
  nchips=$(field "$line" chips)
  for chip in 0 $((nchips - 1)); do
    ((nchips > 0)) || break
    line=$("$bin" --sweep --wrong-front "$chip" --quiet --print-pixels 0 2>/dev/null)
    rc=$?
    m=$(field "$line" mismatches)
    if ((rc == 1)) && ((m > 0)); then
      pass "$key wrong front bit chip $chip caught" "model with chip $chip's bit flipped: $m mismatching beats, exit 1"
    else
      fail "$key wrong front bit chip $chip caught" "rc $rc: $line"
    fi
    ((nchips > 1)) || break
  done
done

# 3b. frames carry their configuration: on the 64-leaf tree, 1x1 and 2x2 frames by turns,
#     each with the next view (octants, axes, perspective eyes) and mode of the sweep:
#     bit-exact under stalls, and >= 0.95 pixel per clock at full rate
bin=$(build 4x4x4 all 16) && {
  line=$("$bin" --tiny 2000 --seed 3 --stall 0.3 --backpressure 0.3 --quiet 2>"$tmp/err"); rc=$?
  m=$(field "$line" mismatches) lost=$(field "$line" lost) ex=$(field "$line" extra) fl=$(field "$line" flags_bad)
  if ((rc == 0)) && [[ "$m$lost$ex$fl" == 0000 ]]; then
    pass "N64 tiny frames stalls" "$(field "$line" frames) frames of 1x1 and 2x2 by turns, each with its own view and mode: $(field "$line" pixels) root beats equal to the C model, flags equal"
  else fail "N64 tiny frames stalls" "rc $rc: $line $(head -3 "$tmp/err")"; fi
  line=$("$bin" --tiny 2000 --no-stall --quiet 2>"$tmp/err"); rc=$?
  ppc=$(field "$line" pixels/cycle)
  if ((rc == 0)) && awk -v p="$ppc" 'BEGIN{exit !(p >= 0.95)}'; then
    pass "N64 tiny frames full rate" "$ppc pixels/clock over $(field "$line" pixels) pixels in $(field "$line" cycles) cycles (>= 0.95): a new configuration every frame costs nothing"
  else fail "N64 tiny frames full rate" "rc $rc, $ppc pixels/clock: $line"; fi
  line=$("$bin" --tiny 2000 --wrong-front 5 --quiet --print-pixels 0 2>/dev/null); rc=$?
  if ((rc == 1)) && (($(field "$line" mismatches) > 0)); then
    pass "N64 tiny frames wrong front caught" "$(field "$line" mismatches) mismatching beats with chip 5's bit flipped in the model"
  else fail "N64 tiny frames wrong front caught" "rc $rc: $line"; fi
}

# 4. more ways the comparison must fail (on the 64-leaf tree): ROUND, a dropped beat,
#    a duplicated beat
bin=$(build 4x4x4 all 16) && {
  line=$("$bin" --sweep --wrong-round --quiet --print-pixels 0 2>/dev/null); rc=$?
  m=$(field "$line" mismatches)
  if ((rc == 1 && m > 0)); then pass "wrong ROUND caught" "model with ROUND=0: $m mismatching beats"; else fail "wrong ROUND caught" "rc $rc: $line"; fi
  line=$("$bin" --sweep --inject-drop 1000 --quiet --print-pixels 0 2>/dev/null); rc=$?
  if ((rc == 1)) && [[ $(field "$line" lost) == 1 && $(field "$line" skipped) == 1 ]]; then
    pass "dropped beat caught" "root beat 1000 discarded: lost 1, skipped 1, $(field "$line" mismatches) mismatches"
  else fail "dropped beat caught" "rc $rc: $line"; fi
  line=$("$bin" --sweep --inject-dup 1000 --quiet --print-pixels 0 2>/dev/null); rc=$?
  if ((rc == 1)) && [[ $(field "$line" duplicated) == 1 && $(field "$line" extra) == 1 ]]; then
    pass "duplicated beat caught" "root beat 1000 checked twice: duplicated 1, extra 1"
  else fail "duplicated beat caught" "rc $rc: $line"; fi
}

# 5. stream files in and out: leaves from `stream gen`, matched by block id (given in
#    reverse order); the root stream written by the RTL is the same under different
#    stall patterns, and different with a wrong front bit
bin=$(build 3x1x1 all 16) && {
  "$BIN/semiframe-stream" gen --size 32x4 --grid 3x1x1 --prefix "$tmp/leaf" --seed 5
  ok=1
  "$bin" --view-dir -1,0.5,0.2 --seed 1 --out "$tmp/r1.sfs" --quiet "$tmp/leaf2.sfs" "$tmp/leaf1.sfs" "$tmp/leaf0.sfs" >"$tmp/l1" || ok=0
  "$bin" --view-dir -1,0.5,0.2 --seed 9 --stall 0.6 --out "$tmp/r2.sfs" --quiet "$tmp/leaf0.sfs" "$tmp/leaf1.sfs" "$tmp/leaf2.sfs" >"$tmp/l2" || ok=0
  "$BIN/semiframe-stream" diff "$tmp/r1.sfs" "$tmp/r2.sfs" >"$tmp/d" || ok=0
  "$bin" --view-dir 1,0.5,0.2 --out "$tmp/r3.sfs" --quiet "$tmp/leaf0.sfs" "$tmp/leaf1.sfs" "$tmp/leaf2.sfs" >/dev/null || ok=0
  "$BIN/semiframe-stream" diff "$tmp/r1.sfs" "$tmp/r3.sfs" >/dev/null && ok=0
  if ((ok)); then
    pass "stream files" "leaves from files (any order, by block id), root streams equal across stall patterns, differ with the view"
  else
    fail "stream files" "$(cat "$tmp/l1" "$tmp/l2" "$tmp/d")"
  fi
  "$bin" "$tmp/leaf0.sfs" "$tmp/leaf1.sfs" >/dev/null 2>"$tmp/e"; rc=$?
  if ((rc == 2)) && grep -q "2 leaf files, but this tree has 3 leaves" "$tmp/e"; then
    pass "harness rejects wrong leaf count" "$(cat "$tmp/e")"
  else fail "harness rejects wrong leaf count" "rc $rc $(cat "$tmp/e")"; fi
  # leaves of the wrong W (all of them, so "like the first leaf" would be no answer) and
  # of the wrong size: the message names the leaf and what the tree expects
  "$BIN/semiframe-stream" gen --size 32x4 --grid 3x1x1 --w 12 --prefix "$tmp/w12_" --seed 5
  "$bin" --quiet "$tmp/w12_0.sfs" "$tmp/w12_1.sfs" "$tmp/w12_2.sfs" >/dev/null 2>"$tmp/e"; rc=$?
  if ((rc == 2)) && grep -q "w12_0.sfs (leaf 0): W=12, but this tree was built for W=16" "$tmp/e"; then
    pass "harness names a leaf of the wrong W" "$(cat "$tmp/e")"
  else fail "harness names a leaf of the wrong W" "rc $rc $(cat "$tmp/e")"; fi
  "$BIN/semiframe-stream" gen --size 16x4 --grid 3x1x1 --prefix "$tmp/small" --seed 5
  "$bin" --quiet "$tmp/leaf0.sfs" "$tmp/small1.sfs" "$tmp/leaf2.sfs" >/dev/null 2>"$tmp/e"; rc=$?
  if ((rc == 2)) && grep -q "small1.sfs (leaf 1): 16x4 volume stream, but leaf 0 (.*leaf0.sfs) is 32x4 volume" "$tmp/e"; then
    pass "harness names a leaf of the wrong size" "$(cat "$tmp/e")"
  else fail "harness names a leaf of the wrong size" "rc $rc $(cat "$tmp/e")"; fi
}

# 6. the monitors in the tree fire: a leaf source breaking the handshake stops a checked
#    tree with the instance and the signal; the plain tree (no monitors) runs on.
chk=$(build 2x2x2 all 16) && plain=$(build 2x2x2 all 16 0 "") && {
  for f in "valid-drop 5:tvalid: dropped before the handshake" "data-change 2:tdata: changed while tvalid && !tready"; do
    inj=${f%%:*} want=${f#*:}
    # (the monitor's report is on standard output, the harness's on standard error)
    # ($fatal aborts the process: the subshell keeps the shell's "Aborted" note quiet)
    ("$chk" --sweep --seed 3 --inject-$inj --quiet >"$tmp/o" 2>&1; exit $?) 2>/dev/null; rc=$?
    hit=$(grep -m1 "^sf_axis_check: TOP.sf_tree.u_chip[0-9]*.chk_[ab]: cycle [0-9]* .*: $want" "$tmp/o")
    if ((rc != 0)) && [[ -n $hit ]] && ! grep -q -- "-> ok" "$tmp/o"; then
      pass "monitors catch --inject-$inj" "exit $rc: $hit"
    else
      fail "monitors catch --inject-$inj" "rc $rc, expected a '$want' report: $(head -3 "$tmp/o")"
    fi
    "$plain" --sweep --seed 3 --inject-$inj --quiet >"$tmp/o" 2>&1; rc=$?
    if ! grep -q "^sf_axis_check" "$tmp/o" && grep -q "frames 46" "$tmp/o"; then
      pass "plain tree has no monitors (--inject-$inj)" "the same fault runs to the end without them (exit $rc)"
    else
      fail "plain tree has no monitors (--inject-$inj)" "rc $rc: $(head -3 "$tmp/o")"
    fi
  done
}
# 7. the benchmark's floor chips (tb/floor, CHIPS=... make bench-tree) are what the
#    benchmark says: the minimal and comb chips composite bit-exactly under stalls and
#    monitors (and a wrong front bit is caught on them too), the null chip's beats all
#    mismatch.
for fl in minimal comb; do
  fbin=$(build 2x2x2 all 16 0 "--checked --rtl tb/floor/$fl --tag floor-$fl") || continue
  line=$("$fbin" --sweep --seed 4 --quiet 2>&1); rc=$?
  if ((rc == 0)) && [[ $(field "$line" mismatches) == 0 && $(field "$line" frames) == 46 ]]; then
    pass "floor chip $fl" "46 frames under stalls and monitors equal to the C model, latency $(field "$line" latency)"
  else fail "floor chip $fl" "rc $rc: $line"; fi
  "$fbin" --sweep --seed 4 --wrong-front 0 --quiet >/dev/null 2>&1; rc=$?
  if ((rc == 1)); then pass "floor chip $fl, wrong front bit caught" "exit 1"
  else fail "floor chip $fl, wrong front bit caught" "rc $rc"; fi
done
null=$(build 2x2x2 all 16 0 "--rtl tb/floor/null --tag floor-null") && {
  line=$("$null" --random 16x8 --no-stall --quiet --print-pixels 0 2>&1); rc=$?
  if ((rc == 1)) && [[ $(field "$line" mismatches) == 128 ]]; then
    pass "floor chip null mismatches" "all 128 root beats differ from the model (exit 1), as documented"
  else fail "floor chip null mismatches" "rc $rc: $line"; fi
}
((fails == 0))
