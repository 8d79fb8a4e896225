#!/usr/bin/env bash
# sim_waves.sh — `make waves` (target test-waves): a wave dump of a pixel window
# only, in FST and in VCD; GTKWave save files whose every trace is in the dump and is
# displayed by GTKWave run headless (scripts/gtkw_check.sh; misspelt names must fail
# both checks); the default window opens on busy data (the root beat under the
# marker is a real pixel, not the identity).
set -uo pipefail
BIN=${BIN:-build/bin}
OUT=${OUT:-build/sim-test-waves}
rm -rf "$OUT"
mkdir -p "$OUT"
. "$(dirname "$0")/../scripts/lib.sh"

small=(--set image.width=64 --set image.height=48)
# window: x 10..29 of lines 20..21 -> root pixels 20*64+10 .. 21*64+29
"$BIN/semiframe-sim" --default --waves --window 10,20,30,22 --out "$OUT/fst" "${small[@]}" >"$OUT/fst.log" 2>&1
rc=$?
if ((rc == 0)) && [[ -s $OUT/fst/waves.fst && -s $OUT/fst/waves.gtkw ]]; then
  pass waves-fst "exit 0, $(stat -c %s "$OUT/fst/waves.fst") byte FST and a save file"
else
  fail waves-fst "exit $rc (log $OUT/fst.log)"; tail -5 "$OUT/fst.log"
fi
# every trace of the save file in the dump and displayed by GTKWave (headless)
if m=$(scripts/gtkw_check.sh "$OUT/fst/waves.gtkw" "$OUT/fst/waves.png"); then
  pass waves-gtkw-resolves "$m"
else
  fail waves-gtkw-resolves "$m"
fi
# a save file with a misspelt trace and a misspelt lane bus must fail both checks
sed 's/TOP\.m_axis_tdata\[/TOP.m_axis_tdota[/; s/^TOP\.stat_sat$/TOP.stat_sta/' "$OUT/fst/waves.gtkw" >"$OUT/fst/bad.gtkw"
if ! m=$(scripts/gtkw_check.sh "$OUT/fst/bad.gtkw") && [[ $m == *stat_sta* && $m == *tdota* ]]; then
  pass waves-gtkw-check-fails "misspelt names are reported: ${m#*: }"
else
  fail waves-gtkw-check-fails "misspelt names went unnoticed: $m"
fi
if ! m=$(scripts/gtkw_check.sh --gtkwave-only "$OUT/fst/bad.gtkw") && [[ $m == *stat_sta* ]]; then
  pass waves-gtkw-headless-fails "GTKWave itself leaves the misspelt trace out: ${m#*: }"
else
  fail waves-gtkw-headless-fails "GTKWave's list did not show the missing trace: $m"
fi
fst2vcd -f "$OUT/fst/waves.fst" -o "$OUT/fst/conv.vcd" >/dev/null 2>&1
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
if m=$(scripts/gtkw_check.sh "$OUT/vcd/waves.gtkw"); then pass waves-vcd-resolves "$m"; else fail waves-vcd-resolves "$m"; fi

# The default window: the save file's marker sits on the window's first root beat,
# which must be a valid, non-identity pixel; the value at the marker read from the VCD.
"$BIN/semiframe-sim" --default --waves --vcd --out "$OUT/busy" "${small[@]}" >"$OUT/busy.log" 2>&1
rc=$?
at_marker() { # VCD, signal name, time -> its value (binary) at that time
  awk -v name="$2" -v t="$3" '
    $1=="$scope"{s[++d]=$3} $1=="$upscope"{d--}
    $1=="$var"{p=s[1]; for(i=2;i<=d;i++) p=p"."s[i]; if (p"."$5==name) id=$4}
    /^#/ {if (substr($0,2)+0 > t) exit; next}
    id!="" && /^b/ && $2==id {v=substr($1,2)}
    id!="" && /^[01xz]/ && substr($0,2)==id {v=substr($0,1,1)}
    END {print v}' "$1"
}
# busy DIR: "T VALUE" of the root beat under DIR/waves.gtkw's marker; exit 0 when it is
# a valid beat and not the identity pixel (T = all-ones, colour 0)
busy() {
  local marker v valid hex
  marker=$(awk '/^\*/{print $2; exit}' "$1/waves.gtkw" 2>/dev/null)
  v=$(at_marker "$1/waves.vcd" TOP.m_axis_tdata "$marker")
  valid=$(at_marker "$1/waves.vcd" TOP.m_axis_tvalid "$marker")
  [[ -n $v && $v != *[xz]* ]] || { echo "t=$marker no value"; return 1; }
  hex=$(printf '%016X' "$((2#$v))")
  echo "t=$marker $hex"
  [[ $valid == 1 && $hex != FFFF000000000000 ]]
}
if ((rc == 0)) && m=$(busy "$OUT/busy"); then
  pass waves-busy-window "$(grep -o 'waves: [^;]*' "$OUT/busy.log"); root beat at the marker $m"
else
  fail waves-busy-window "exit $rc, root beat at the marker $m (log $OUT/busy.log)"
fi
# the same check on a window over the empty top-left corner must refuse its beat
if ! m=$(busy "$OUT/vcd"); then
  pass waves-busy-check-fails "the corner window's marker beat is refused: $m"
else
  fail waves-busy-check-fails "an empty window passed as busy: $m"
fi
((fails == 0))
