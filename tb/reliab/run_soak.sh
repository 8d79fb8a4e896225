#!/usr/bin/env bash
# run_soak.sh smoke|long GRID BEATS — build the soak for GRID (tb/reliab/soak_build.sh)
# and run it.
#   smoke: BEATS root beats must pass with 0 lost/duplicated/extra/mismatched, and
#          the two self-checks must fail as they should: a corrupted model beat gives
#          exactly 1 mismatch; a leaf that skips one beat fails the run (a monitor or
#          the beat check). Prints PASS/FAIL lines (make test).
#   long:  the soak itself (make soak): BEATS root beats, progress on stderr, the
#          summary line and build/soak/soak.json; exit status of the soak.
set -uo pipefail
mode=$1 grid=$2 beats=$3
plain=()
[[ ${SOAK_PLAIN:-0} == 1 ]] && plain=(--plain)
bin=$(tb/reliab/soak_build.sh --grid "$grid" "${plain[@]}") || { echo "FAIL soak-build-$grid: soak_build.sh failed"; exit 1; }
log=build/soak/$mode-$grid.log
if [[ $mode == long ]]; then
  nice "$bin" --beats "$beats" --json build/soak/soak.json ${SOAK_ARGS:-} 2>&1 | tee "$log"
  exit "${PIPESTATUS[0]}"
fi
status=0
out=$("$bin" --beats "$beats" --seed 3 2>&1); rc=$?
printf '=== clean\n%s\n' "$out" >"$log"
if ((rc == 0)) && grep -q -- '-> ok$' <<<"$out"; then
  echo "PASS soak-smoke-$grid: $(grep -o 'root beats.*hang 0' <<<"$out")"
else
  echo "FAIL soak-smoke-$grid: $(tail -n 3 <<<"$out")"; status=1
fi
k=$((beats / 2 + 17))
out=$("$bin" --beats "$beats" --seed 3 --fault-model $k 2>&1); rc=$?
printf '=== fault-model\n%s\n' "$out" >>"$log"
if ((rc == 1)) && grep -q ' mismatches 1 lost 0 duplicated 0 extra 0 ' <<<"$out"; then
  echo "PASS soak-can-fail-model-$grid: one corrupted expected beat ($k) is reported as exactly 1 mismatch"
else
  echo "FAIL soak-can-fail-model-$grid: a corrupted expected beat was not reported as 1 mismatch (exit $rc)"; status=1
fi
out=$("$bin" --beats "$beats" --seed 3 --fault-drop $k 2>&1); rc=$?
printf '=== fault-drop\n%s\n' "$out" >>"$log"
if ((rc != 0)) && grep -qE 'sf_axis_(pair_)?check: .*cycle [0-9]+|mismatches [1-9]' <<<"$out"; then
  why=$(grep -m1 -oE 'sf_axis_(pair_)?check: [^ ]+: cycle [0-9]+ \(t=[0-9]+\): [a-z_]+: [^(]*' <<<"$out" || grep -o 'mismatches [0-9]* lost [0-9]*' <<<"$out")
  echo "PASS soak-can-fail-drop-$grid: a leaf that skips beat $k fails the soak (exit $rc): $why"
else
  echo "FAIL soak-can-fail-drop-$grid: a dropped leaf beat went unnoticed (exit $rc)"; status=1
fi
exit $status
