#!/usr/bin/env bash
# sim_e2e.sh — `semiframe sim` end to end (target test-sim, docs/sim.md "Tests").
#
#   1. the default scene through the RTL tree: exit 0, mismatches 0 in report.json;
#      and the same check made to fail: a flipped bit in the C model's root must give
#      mismatches 1 and exit 1;
#   2. every scene in scenes/ at a small image (64x48) through the RTL tree, and the
#      default one under random stalls and backpressure;
#   3. culling: the empty-block scene models fewer blocks than it has, and its culled
#      RTL root stream is bit-identical to the full tree's under ROUND=1; under
#      ROUND=0 (T = 1.0 is no identity there) the two differ, and by how much is reported;
#   4. the renderer and driver under ASan/UBSan (C model only) on the default scene, a
#      file volume in Z mode with a perspective camera, and a culled tree.
# Prints one PASS/FAIL line per check (tests/run_all.sh counts them).
set -uo pipefail
BIN=${BIN:-build/bin}
OUT=${OUT:-build/sim-test}
SIM=$BIN/semiframe-sim
. "$(dirname "$0")/../scripts/lib.sh"
# number after "key": in a report.json
jnum() { grep -o "\"$2\": [-0-9.]*" "$1" | head -n1 | awk '{print $2}'; }
rm -rf "$OUT"
mkdir -p "$OUT"

# 1. default scene, full size
"$SIM" --default --out "$OUT/default" >"$OUT/default.log" 2>&1
rc=$?
rep=$OUT/default/report.json
m=$( [[ -f $rep ]] && jnum "$rep" mismatches)
ppc=$( [[ -f $rep ]] && jnum "$rep" pixels_per_cycle)
if ((rc == 0)) && [[ $m == 0 && -s $OUT/default/image.png && -s $OUT/default/root.sfs ]]; then
  pass sim-default "exit 0, mismatches 0, $(jnum "$rep" pixels) pixels, $ppc px/cycle, PSNR $(jnum "$rep" psnr_db) dB"
else
  fail sim-default "exit $rc, mismatches '$m' (log $OUT/default.log)"; tail -5 "$OUT/default.log"
fi
# the check can fail: one wrong expected bit
"$SIM" --default --out "$OUT/fault" --inject-fault 1234 --set image.width=64 --set image.height=48 >"$OUT/fault.log" 2>&1
rc=$?
m=$( [[ -f $OUT/fault/report.json ]] && jnum "$OUT/fault/report.json" mismatches)
fp=$( [[ -f $OUT/fault/report.json ]] && jnum "$OUT/fault/report.json" first_mismatch)
if ((rc == 1)) && [[ $m == 1 && $fp == 1234 ]]; then
  pass sim-detects-fault "flipped bit at pixel 1234 -> exit 1, mismatches 1, first_mismatch 1234"
else
  fail sim-detects-fault "flipped bit -> exit $rc, mismatches '$m', first '$fp' (want 1, 1, 1234)"
fi

# 2. every scene, small image; two at a time (the builds dominate). The default
# scene's tree (shared with mr_head's) was built by step 1, so no two runs build the
# same cache entry at once.
run_scene() {
  local scene=$1 name rc rep m
  name=$(basename "$scene" .ini)
  "$SIM" "$scene" --out "$OUT/$name" --set image.width=64 --set image.height=48 >"$OUT/$name.log" 2>&1
  rc=$?
  rep=$OUT/$name/report.json
  m=$( [[ -f $rep ]] && jnum "$rep" mismatches)
  if ((rc == 0)) && [[ $m == 0 && -s $OUT/$name/image.png ]]; then
    echo "PASS sim-scene-$name: exit 0, mismatches 0, blocks $(jnum "$rep" blocks_modelled)/$(jnum "$rep" blocks_total), $(jnum "$rep" chips) chips, max $(jnum "$rep" max_err_lsb) LSB"
  else
    echo "FAIL sim-scene-$name: exit $rc, mismatches '$m' (log $OUT/$name.log)"
    tail -5 "$OUT/$name.log" | sed 's/^/    /'
  fi >"$OUT/$name.result"
}
scenes=(scenes/*.ini)
for ((i = 0; i < ${#scenes[@]}; i += 2)); do
  run_scene "${scenes[i]}" &
  ((i + 1 < ${#scenes[@]})) && run_scene "${scenes[i + 1]}" &
  wait
done
for scene in "${scenes[@]}"; do
  r=$OUT/$(basename "$scene" .ini).result
  if [[ -f $r ]]; then
    cat "$r"
    grep -q '^FAIL' "$r" && fails=$((fails + 1))
  else
    fail "sim-scene-$(basename "$scene" .ini)" "no result"
  fi
done

# the same path under random leaf gaps and root backpressure: nothing lost, same root
"$SIM" --default --stalls --seed 3 --out "$OUT/stalls" --set image.width=64 --set image.height=48 >"$OUT/stalls.log" 2>&1
rc=$?
rep=$OUT/stalls/report.json
if ((rc == 0)) && [[ $(jnum "$rep" mismatches) == 0 && $(jnum "$rep" lost_beats) == 0 && $(jnum "$rep" duplicated_beats) == 0 ]] &&
   cmp -s "$OUT/stalls/root.sfs" "$OUT/fault/model_root.sfs"; then
  pass sim-stalls "random stalls: mismatches 0, lost 0, duplicated 0, $(jnum "$rep" pixels_per_cycle) px/cycle, root == the unstalled model root"
else
  fail sim-stalls "exit $rc (log $OUT/stalls.log)"
fi

# 3. culling is lossless under ROUND=1 (the scene's own), and not under ROUND=0
E=scenes/empty_blocks.ini
small=(--set image.width=64 --set image.height=48)
rep=$OUT/empty_blocks/report.json
bm=$(jnum "$rep" blocks_modelled); bt=$(jnum "$rep" blocks_total)
if [[ -n $bm && -n $bt ]] && ((bm < bt)); then
  pass cull-models-fewer "blocks_modelled $bm < blocks_total $bt, chips $(jnum "$rep" chips)"
else
  fail cull-models-fewer "blocks_modelled '$bm', blocks_total '$bt'"
fi
# the full tree through the RTL too (its own build: 16 leaves, 15 chips)
"$SIM" "$E" --out "$OUT/eb-full" --no-cull "${small[@]}" >"$OUT/eb-full.log" 2>&1
rc=$?
fr=$OUT/eb-full/report.json
if ((rc == 0)) && [[ $(jnum "$fr" mismatches) == 0 && $(jnum "$fr" chips) == 15 ]] &&
   cmp -s "$OUT/empty_blocks/root.sfs" "$OUT/eb-full/root.sfs"; then
  pass cull-lossless-round1 "culled tree (7 chips) RTL root stream == full tree (15 chips) RTL root stream, byte for byte"
else
  fail cull-lossless-round1 "culled and full-tree root streams differ (full run exit $rc, log $OUT/eb-full.log)"
fi
if cmp -s "$OUT/empty_blocks/image.png" "$OUT/eb-full/image.png"; then
  pass cull-same-image "culled and full-tree images identical"
else
  fail cull-same-image "images differ"
fi
"$SIM" "$E" --out "$OUT/eb-r0" --model-only --set chip.round=0 "${small[@]}" >"$OUT/eb-r0.log" 2>&1
"$SIM" "$E" --out "$OUT/eb-r0-full" --model-only --no-cull --set chip.round=0 "${small[@]}" >"$OUT/eb-r0-full.log" 2>&1
d=$("$BIN/semiframe-stream" diff "$OUT/eb-r0/root.sfs" "$OUT/eb-r0-full/root.sfs" 2>&1)
if (($? == 1)); then
  pass cull-differs-round0 "ROUND=0 (mul(x,1.0) = x-1): $d"
else
  fail cull-differs-round0 "ROUND=0 culled and full trees should differ: $d"
fi

# 4. sanitized driver on a small default scene (C model only; the harness is not ours)
for s in --default scenes/mr_head.ini scenes/empty_blocks.ini; do
  n=$(basename "${s#--}" .ini)
  if "$SIM-san" "$s" --model-only --root-inputs "$OUT/san-$n/ri" --out "$OUT/san-$n" --set image.width=40 \
       --set image.height=24 >"$OUT/san-$n.log" 2>&1; then
    pass "sim-sanitized-$n" "semiframe-sim-san $s --model-only --root-inputs at 40x24: clean"
  else
    fail "sim-sanitized-$n" "see $OUT/san-$n.log"; tail -5 "$OUT/san-$n.log"
  fi
done
((fails == 0))
