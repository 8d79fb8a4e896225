#!/usr/bin/env bash
# sim_waves.sh — `make waves` (target test-waves): a wave dump of a pixel window
# only, in FST and in VCD, and GTKWave save files whose every signal exists in the
# dump (checked against the dump's own variable list; a save file with one bogus
# name must fail the same check).
set -uo pipefail
BIN=${BIN:-build/bin}
OUT=${OUT:-build/sim-test-waves}
rm -rf "$OUT"
mkdir -p "$OUT"
. "$(dirname "$0")/../scripts/lib.sh"

# Signals of a dump, as GTKWave names them (scope.scope.name[range]).
signals() {
  local vcd=$1
  awk '$1=="$scope"{s[++d]=$3} $1=="$upscope"{d--}
       $1=="$var"{p=s[1]; for(i=2;i<=d;i++) p=p"."s[i]; n=$5; if ($6 ~ /^\[/) n=n$6; print p"."n}' "$vcd"
}
# Every trace line of a save file (not a comment, flag, label or [setting]).
traces() { grep -v -e '^\[' -e '^@' -e '^-' -e '^\*' "$1"; }
missing() { # save file, signal list file -> names not in the dump
  local n=0
  while read -r t; do grep -qxF "$t" "$2" || { echo "$t"; n=$((n + 1)); }; done < <(traces "$1")
  return $((n > 0))
}

small=(--set image.width=64 --set image.height=48)
# window: x 10..29 of lines 20..21 -> root pixels 20*64+10 .. 21*64+29
"$BIN/semiframe-sim" --default --waves --window 10,20,30,22 --out "$OUT/fst" "${small[@]}" >"$OUT/fst.log" 2>&1
rc=$?
if ((rc == 0)) && [[ -s $OUT/fst/waves.fst && -s $OUT/fst/waves.gtkw ]]; then
  pass waves-fst "exit 0, $(stat -c %s "$OUT/fst/waves.fst") byte FST and a save file"
else
  fail waves-fst "exit $rc (log $OUT/fst.log)"; tail -5 "$OUT/fst.log"
fi
fst2vcd -f "$OUT/fst/waves.fst" -o "$OUT/fst/conv.vcd" >/dev/null 2>&1
signals "$OUT/fst/conv.vcd" >"$OUT/fst/signals.txt"
nt=$(traces "$OUT/fst/waves.gtkw" | wc -l)
if m=$(missing "$OUT/fst/waves.gtkw" "$OUT/fst/signals.txt") && ((nt > 20)); then
  pass waves-gtkw-signals "all $nt traces of the save file are in the dump"
else
  fail waves-gtkw-signals "$nt traces; not in the dump: $m"
fi
# the same check on a save file with one wrong name must fail
sed 's/u_chip0\.cfg_b_front/u_chip0.cfg_b_frnot/; s/TOP\.stat_sat$/TOP.stat_sta/' "$OUT/fst/waves.gtkw" >"$OUT/fst/bad.gtkw"
if ! m=$(missing "$OUT/fst/bad.gtkw" "$OUT/fst/signals.txt") && [[ $m == *stat_sta* ]]; then
  pass waves-gtkw-check-fails "a misspelt trace is reported: $(echo $m)"
else
  fail waves-gtkw-check-fails "a misspelt trace went unnoticed"
fi
# only the window is dumped: clock edges in the dump vs the frame's cycles
edges=$(grep -c '^#' "$OUT/fst/conv.vcd")
cycles=$(grep -o '"cycles": [0-9]*' "$OUT/fst/report.json" | awk '{print $2}')
# the window spans 2 lines of 64 plus the tree's latency: well under 400 cycles
if [[ -n $cycles ]] && ((edges > 0 && edges < 2 * 400 && edges < cycles)); then
  pass waves-window-only "$edges time steps dumped for a frame of $cycles cycles"
else
  fail waves-window-only "$edges time steps dumped, frame $cycles cycles"
fi
"$BIN/semiframe-sim" --default --waves --vcd --window 0,0,8,1 --out "$OUT/vcd" "${small[@]}" >"$OUT/vcd.log" 2>&1
rc=$?
if ((rc == 0)) && head -c 2000 "$OUT/vcd/waves.vcd" 2>/dev/null | grep -q '\$timescale' && grep -q 'waves.vcd' "$OUT/vcd/waves.gtkw"; then
  pass waves-vcd "exit 0, VCD on request ($(stat -c %s "$OUT/vcd/waves.vcd") bytes), save file points at it"
else
  fail waves-vcd "exit $rc (log $OUT/vcd.log)"
fi
((fails == 0))
