#!/usr/bin/env bash
# run_reset.sh VEC_TOOL RTL... — the mid-frame reset and four-state checks of
# tb/reliab/reset_tb.v under Icarus, for W = 8, 16, 24 and the reset at the start,
# the middle and the end of a frame; then the two deliberately failing runs that
# show the checks can fail (a stale expectation; an X injected on an input that
# must reach, and be reported on, the output). Prints PASS/FAIL lines.
set -uo pipefail
vec_tool=$1; shift
rtl=("$@")
B=build/reliab/reset
mkdir -p "$B"
log=$B/run.log
: >"$log"
status=0
WIDTH=8 HEIGHT=4 FRAMES=5
P=$((WIDTH * HEIGHT))

build() { # name W extra-iverilog-args...
  local name=$1 w=$2; shift 2
  iverilog -g2005 -Wall -s reset_tb -o "$B/$name.vvp" -Preset_tb.W="$w" -Preset_tb.WIDTH=$WIDTH -Preset_tb.HEIGHT=$HEIGHT \
    -Preset_tb.FRAMES=$FRAMES "$@" tb/reliab/reset_tb.v "${rtl[@]}" >>"$log" 2>&1
}

for w in 8 16 24; do
  "$vec_tool" "$w" $WIDTH $HEIGHT $FRAMES $((1000 + w)) "$B" >>"$log" 2>&1 && mkdir -p "$B/w$w" &&
    mv "$B"/{a,b,exp,cfg}.hex "$B/w$w/" || { echo "FAIL reset-vectors-w$w: reset_vec failed; see $log"; status=1; continue; }
  for after in 13 0 $((P - 1)); do
    name=w${w}_at$after
    if ! build "$name" "$w" -Preset_tb.RESET_AFTER=$after; then
      echo "FAIL reset-build-$name: iverilog failed; see $log"; status=1; continue
    fi
    out=$(vvp -n "$B/$name.vvp" +vec="$B/w$w" +seed=$after 2>&1)
    rc=$?
    printf '=== %s (rc=%d)\n%s\n' "$name" "$rc" "$out" >>"$log"
    npass=$(grep -c '^PASS ' <<<"$out")
    # Tag each line with the reset position so that the names stay unique.
    grep -E '^(PASS|FAIL) ' <<<"$out" | sed -E "s/^(PASS|FAIL) ([^:]*):/\1 \2-at$after:/"
    if ((rc != 0 || npass != 3)); then
      echo "FAIL reset-run-$name: the bench stopped early (exit $rc, $npass of 3 checks passed):"
      grep -m3 -E 'sf_axis|FATAL' <<<"$out" | sed 's/^/    /'
      status=1
    fi
  done
done

# The checks can fail: expecting the interrupted frame to continue must be reported.
out=$(vvp -n "$B/w16_at13.vvp" +vec="$B/w16" +seed=13 +expect_stale 2>&1)
printf '=== expect_stale\n%s\n' "$out" >>"$log"
if grep -q '^FAIL reset-midframe-w16-first-pixel' <<<"$out" && grep -q '^FAIL reset-midframe-w16-frames' <<<"$out"; then
  echo "PASS reset-check-can-fail: a bench expecting the interrupted frame to continue after reset reports the chip's (correct) output as mismatches"
else
  echo "FAIL reset-check-can-fail: a deliberately wrong expectation went unreported"; status=1
fi

# The flags check can fail: stat_drop expected the other way must be reported.
out=$(vvp -n "$B/w16_at13.vvp" +vec="$B/w16" +seed=13 +flip_drop 2>&1)
printf '=== flip_drop\n%s\n' "$out" >>"$log"
if grep -q '^FAIL reset-midframe-w16-flags' <<<"$out"; then
  echo "PASS reset-flags-check-can-fail: a bench expecting stat_drop the other way reports the chip's (correct) flag"
else
  echo "FAIL reset-flags-check-can-fail: a deliberately wrong stat_drop expectation went unreported"; status=1
fi

# Four-state: an X on one input beat reaches the output and the output monitor says so.
if build xinject 16 -DXINJECT; then
  out=$(vvp -n "$B/xinject.vvp" +vec="$B/w16" +seed=13 2>&1)
  printf '=== xinject\n%s\n' "$out" >>"$log"
  line=$(grep -m1 -E '^sf_axis_check: [a-z_.]*dut\.chk_m: cycle [0-9]+ .*tdata: X or Z while tvalid' <<<"$out")
  if [[ -n $line ]]; then
    echo "PASS fourstate-x-reaches-output-fails: X on one input beat is reported at the chip output: $line"
  else
    echo "FAIL fourstate-x-reaches-output-fails: an X on an input beat was not reported on m_axis"; status=1
  fi
else
  echo "FAIL fourstate-build: iverilog failed; see $log"; status=1
fi
exit $status
