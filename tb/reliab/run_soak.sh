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
  # SOAK_CHUNKS runs of BEATS/SOAK_CHUNKS beats with seeds 1..SOAK_CHUNKS, SOAK_JOBS at
  # a time: each run is a complete soak (its own summary and JSON), so a long soak
  # cut short still leaves whole, checked runs; the totals are summed at the end.
  chunks=${SOAK_CHUNKS:-1} jobs=${SOAK_JOBS:-1}
  per=$(awk -v b="$beats" -v c="$chunks" 'BEGIN{printf "%.0f", (b + c - 1) / c}')
  : >"$log"
  pids=()
  rm -f build/soak/soak-*.out build/soak/soak-*.json build/soak/soak-*.rc build/soak/soak-*.err
  for ((k = 1; k <= chunks; k++)); do
    ( nice "$bin" --beats "$per" --seed $k --json build/soak/soak-$k.json ${SOAK_ARGS:-} \
        >build/soak/soak-$k.out 2>build/soak/soak-$k.err; echo $? >build/soak/soak-$k.rc ) &
    pids+=($!)
    if ((${#pids[@]} >= jobs)); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
  done
  wait
  rc=0
  for ((k = 1; k <= chunks; k++)); do
    cat build/soak/soak-$k.out | tee -a "$log"
    [[ $(cat build/soak/soak-$k.rc) == 0 ]] || rc=1
  done
  awk 'match($0, /root beats [0-9]+/) { split(substr($0, RSTART, RLENGTH), a, " "); got += a[3] }
       match($0, /mismatches [0-9]+ lost [0-9]+ duplicated [0-9]+ extra [0-9]+/) {
         split(substr($0, RSTART, RLENGTH), b, " "); mm += b[2]; lo += b[4]; du += b[6]; ex += b[8] }
       match($0, /sim_s [0-9.]+/) { split(substr($0, RSTART, RLENGTH), c, " "); s += c[2] }
       END { printf "soak total: %d runs, %d root beats, mismatches %d lost %d duplicated %d extra %d, %.0f s of simulation, %.0f beats/s per run\n", NR, got, mm, lo, du, ex, s, got / (s > 0 ? s : 1) }' \
    $(for ((k = 1; k <= chunks; k++)); do echo build/soak/soak-$k.out; done) | tee -a "$log"
  exit $rc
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
